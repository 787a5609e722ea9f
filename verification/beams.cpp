// Beam natural frequencies of the FE model against the closed forms of Euler–Bernoulli beams (the same
// references as tests/engine/test_beam_modes.cpp).
#include <cmath>
#include <string>

#include "engine/modes.hpp"
#include "engine/structure.hpp"
#include "verification/groups.hpp"
#include "verification/reference.hpp"

namespace viaduct::verification {
namespace {

// The seed's Skidträsk deck (Cantero et al. 2016 §3): EI written "172.2 MNm2", which with its 3.86 Hz can
// only be GN·m² (seed-notes.md); μ = 15 575 kg/m without the track.
constexpr double EI = 1.722e11, mu = 15575.0;

BridgeInput beam(std::vector<double> spans, double element_m) {
  BridgeInput b;
  b.spans_m = spans;
  b.EI_Nm2.assign(spans.size(), EI);
  b.mass_kg_per_m.assign(spans.size(), mu);
  b.element_m = element_m;
  return b;
}

// "f<n> [Hz]", built by appending (GCC 12 warns falsely, -Wrestrict, on "f" + std::to_string(n) at -O3).
std::string frequency_label(int n) {
  std::string s = "f";
  s += std::to_string(n);
  s += " [Hz]";
  return s;
}

std::vector<double> fe_frequencies(const BridgeInput& b, int n) {
  const StructureModel m = StructureModel::build(b, std::nullopt);
  return compute_modes(m.stiffness(), m.mass(), n).frequencies_hz;
}

CaseResult simply_supported() {
  CaseResult r;
  r.purpose = "Bending frequencies of a simply supported Euler–Bernoulli beam (36 m, 20 Hermite elements).";
  r.reference = "Closed form fₙ = n²π/(2L²)·√(EI/μ), n = 1, 2, 3.";
  r.source =
      "Euler–Bernoulli beam theory (e.g. Clough & Penzien, Dynamics of Structures, §18); Skidträsk deck data: Cantero et al. "
      "2016 §3";
  const double L = 36.0;
  const auto f = fe_frequencies(beam({L}, L / 20), 3);
  for (int n = 1; n <= 3; ++n)
    add_check(r, frequency_label(n), f[n - 1], reference::beam_frequency_hz(n * M_PI, L, EI, mu), 5e-3);
  return r;
}

CaseResult fixed_fixed() {
  CaseResult r;
  r.purpose = "Bending frequencies of a beam clamped at both ends (20 m, 24 elements).";
  r.reference = "Closed form with βL = 4.730041, 7.853205, 10.995608, the roots of cos βL·cosh βL = 1.";
  r.source = "Euler–Bernoulli beam theory (e.g. Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1)";
  const double L = 20.0;
  BridgeInput b = beam({L}, L / 24);
  b.supports = {{0.0, SupportStiffness::rigid(), SupportStiffness::rigid()},
                {L, SupportStiffness::rigid(), SupportStiffness::rigid()}};
  const auto f = fe_frequencies(b, 3);
  const double betaL[] = {4.730040745, 7.853204624, 10.995607838};
  for (int n = 0; n < 3; ++n) add_check(r, frequency_label(n + 1), f[n], reference::beam_frequency_hz(betaL[n], L, EI, mu), 5e-3);
  return r;
}

CaseResult continuous() {
  CaseResult r;
  r.purpose = "Bending frequencies of a beam continuous over two equal 25 m spans.";
  r.reference =
      "Antisymmetric modes are those of one simply supported span (βL = π, 2π); the first symmetric mode "
      "has zero slope over the middle support: the clamped–pinned span, tan βL = tanh βL, βL = 3.926602.";
  r.source = "Euler–Bernoulli beam theory (e.g. Blevins, Table 8-1, clamped–pinned beam)";
  const double L = 25.0;
  const auto f = fe_frequencies(beam({L, L}, 0.5), 3);
  add_check(r, "f1 [Hz] (antisymmetric)", f[0], reference::beam_frequency_hz(M_PI, L, EI, mu), 5e-3);
  add_check(r, "f2 [Hz] (symmetric)", f[1], reference::beam_frequency_hz(3.926602312, L, EI, mu), 5e-3);
  add_check(r, "f3 [Hz] (antisymmetric)", f[2], reference::beam_frequency_hz(2 * M_PI, L, EI, mu), 5e-3);
  return r;
}

CaseResult elastic_supports() {
  CaseResult r;
  r.purpose =
      "A stiff 10 m beam on two elastic bearings bounces and pitches as a rigid body; soft-beam bearings tend "
      "to the simply supported beam as they stiffen.";
  r.reference =
      "Rigid beam of mass μL on springs k at its ends: bounce ω² = 2k/(μL), pitch ω² = 6k/(μL) "
      "(rotary inertia μL³/12, lever L/2); with k → ∞ the simply supported f₁ = π/(2L²)·√(EI/μ).";
  r.source = "Rigid-body dynamics (closed form); Euler–Bernoulli beam theory";
  const double L = 10.0, k = 5e7;
  BridgeInput b = beam({L}, 0.5);
  b.EI_Nm2 = {1e4 * k * L * L * L};  // 10⁴ times stiffer than the bearings
  b.supports = {{0.0, SupportStiffness::elastic(k), SupportStiffness::free()},
                {L, SupportStiffness::elastic(k), SupportStiffness::free()}};
  const auto f = fe_frequencies(b, 2);
  add_check(r, "bounce [Hz]", f[0], std::sqrt(2 * k / (mu * L)) / (2 * M_PI), 2e-3);
  add_check(r, "pitch [Hz]", f[1], std::sqrt(6 * k / (mu * L)) / (2 * M_PI), 2e-3);
  const double L2 = 20.0;
  BridgeInput s = beam({L2}, 0.5);
  s.supports = {{0.0, SupportStiffness::elastic(1e12), SupportStiffness::free()},
                {L2, SupportStiffness::elastic(1e12), SupportStiffness::free()}};
  add_check(r, "f1 [Hz], k = 1e12 N/m on a 20 m span", fe_frequencies(s, 1)[0], reference::beam_frequency_hz(M_PI, L2, EI, mu),
            1e-3);
  // The curve of f₁ against the bearing stiffness, with the two limits.
  Plot p{"First frequency of a 20 m beam against the bearing stiffness", "bearing stiffness k [N/m]", "f1 [Hz]"};
  p.xscale = "log";
  Curve fe{"FE model", false, true}, ss{"simply supported limit", true}, rigid{"rigid-body bounce √(2k/μL)/2π", true};
  for (double kk = 1e7; kk <= 1.01e12; kk *= std::sqrt(10.0)) {
    s.supports[0].vertical = s.supports[1].vertical = SupportStiffness::elastic(kk);
    fe.x.push_back(kk), fe.y.push_back(fe_frequencies(s, 1)[0]);
    ss.x.push_back(kk), ss.y.push_back(reference::beam_frequency_hz(M_PI, L2, EI, mu));
    if (kk <= 1e9) rigid.x.push_back(kk), rigid.y.push_back(std::sqrt(2 * kk / (mu * L2)) / (2 * M_PI));
  }
  p.curves = {fe, ss, rigid};
  r.plots.push_back(p);
  return r;
}

}  // namespace

std::vector<VerificationCase> beam_cases() {
  return {
      {"beam.simply_supported", "Simply supported beam frequencies", "Beam frequencies", false, simply_supported},
      {"beam.fixed_fixed", "Clamped–clamped beam frequencies", "Beam frequencies", false, fixed_fixed},
      {"beam.continuous_two_span", "Two-span continuous beam frequencies", "Beam frequencies", false, continuous},
      {"beam.elastic_supports", "Beam on elastic bearings", "Beam frequencies", false, elastic_supports},
  };
}

}  // namespace viaduct::verification
