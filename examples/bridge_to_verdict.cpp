// ============================================================================================================
//  Worked example: from a bridge to a verdict
// ============================================================================================================
//
//  This program walks through what an engineer does with Viaduct to answer one question: does this bridge
//  pass the EN 1991-2 dynamic checks under high-speed trains? It is written to be read from top to bottom,
//  in the spirit of the deal.II tutorial programs: each step says what it does, why, and which part of
//  Viaduct does it. Build and run it with
//
//      cmake --build build --target example_bridge_to_verdict && build/examples/example_bridge_to_verdict
//
//  The bridge: a 25 m single-span prestressed-concrete deck carrying one ballasted track, with a line speed
//  of 300 km/h. (Invented for the example, but of a common kind.) Everything is in SI units inside: km/h
//  appears only when we print.
//
//  The steps:
//    1. describe the bridge and build its finite-element model (engine/);
//    2. compute its first bending frequency, and check it against the closed form (trust, but verify);
//    3. place the frequency on EN 1991-2 Figure 6.10 and ask Figure 6.9 whether a dynamic analysis is needed;
//    4. choose the damping (Table 6.6 + Δζ) and the speeds to analyse (§6.4.6.2);
//    5. run the ten HSLM-A trains at every speed with the fast modal solver (eurocode/modal_solver.hpp);
//    6. turn the envelope into verdicts (eurocode/checks.hpp) and print the answer;
//    7. the first design fails: change it and check again.
//  The program exits 0 when the final design passes every checkable verdict, 1 otherwise (the `viaduct run`
//  convention).
// ============================================================================================================

#include <cmath>
#include <cstdio>

#include "engine/modes.hpp"
#include "engine/structure.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"

using namespace viaduct;

// Long on purpose: one main read top to bottom, each step of the engineer's check in turn (the walkthrough
// the consumer build compiles against the installed package).
int main() {
  // ---------------------------------------------------------------------------------------------------------
  // Step 1. The bridge.
  //
  // A BridgeInput is plain data (engine/model_input.hpp): spans, bending stiffness and mass per metre per
  // span, supports (default: simply supported at every span end) and the element length of the mesh. The
  // mass must include everything that moves with the deck: for a ballasted track, the ballast, sleepers and
  // rails (here 6 t/m of the 20 t/m). EI is in N·m² — beware of papers that write "MNm2" for GN·m².
  // ---------------------------------------------------------------------------------------------------------
  const double L = 25.0;
  BridgeInput bridge;
  bridge.spans_m = {L};
  bridge.EI_Nm2 = {9.0e10};          // N·m²
  bridge.mass_kg_per_m = {20000.0};  // kg/m, deck + track
  bridge.element_m = 0.5;            // 50 Hermite beam elements: plenty for the first modes

  // The bare-bridge model: no track layers (std::nullopt). The moving-force design checks of EN 1991-2 use
  // the bridge alone; the three-layer track model is for interaction studies (docs/interaction.md).
  const StructureModel model = StructureModel::build(bridge, std::nullopt);
  std::printf("Step 1. %g m simply supported deck, EI = %.3g N·m², μ = %.0f kg/m: %d degrees of freedom\n", L, bridge.EI_Nm2[0],
              bridge.mass_kg_per_m[0], model.n_dofs());

  // ---------------------------------------------------------------------------------------------------------
  // Step 2. Its first bending frequency — and a sanity check.
  //
  // compute_modes solves K φ = ω² M φ (engine/modes.hpp). For a uniform simply supported beam the answer is
  // known in closed form, n₀ = π/(2L²)·√(EI/μ); the FE value should agree to a few parts in a million. This
  // is the habit the verification manual (`viaduct verify`) turns into a suite: check the code on a problem
  // whose answer you know before you trust it on one whose answer you do not.
  // ---------------------------------------------------------------------------------------------------------
  const ModalResult modes = compute_modes(model.stiffness(), model.mass(), 3);
  const double n0 = modes.frequencies_hz[0];
  const double n0_closed_form = M_PI / (2 * L * L) * std::sqrt(bridge.EI_Nm2[0] / bridge.mass_kg_per_m[0]);
  std::printf("Step 2. n0 = %.4f Hz (closed form %.4f Hz, difference %.1e)\n", n0, n0_closed_form,
              std::abs(n0 - n0_closed_form) / n0_closed_form);
  if (std::abs(n0 - n0_closed_form) > 1e-4 * n0_closed_form) {
    std::printf("        the model disagrees with the closed form: stop here and look at the input\n");
    return 3;
  }

  // ---------------------------------------------------------------------------------------------------------
  // Step 3. Where does n₀ fall, and is a dynamic analysis required?
  //
  // EN 1991-2 Figure 6.10 bounds n₀ between two curves of the span; Figure 6.9 is the flow chart that decides
  // whether a dynamic analysis is needed. Viaduct implements both from the fact sheet (they are marked
  // unverified: the standard itself was not available; see docs/eurocode.md). Above 200 km/h on a simple
  // span the chart usually asks for the torsional frequency and Annex F's (v/n₀)lim; without them it says
  // "cannot decide" — and we run the dynamic analysis anyway, which is always allowed.
  // ---------------------------------------------------------------------------------------------------------
  const eurocode::FrequencyAssessment window = eurocode::assess_first_frequency(L, n0);
  std::printf("Step 3. Figure 6.10: %.2f Hz <= n0 <= %.2f Hz? n0 is %s\n", window.limits.lower_hz, window.limits.upper_hz,
              eurocode::to_string(window.position));
  eurocode::ScreeningInput si;
  si.span_m = L;
  si.n0_hz = n0;
  si.max_line_speed_m_per_s = 300 / 3.6;
  const eurocode::ScreeningResult screening = eurocode::dynamic_analysis_required(si);
  std::printf("        Figure 6.9: dynamic analysis %s (%s)\n", eurocode::to_string(screening.decision),
              screening.reason.c_str());

  // ---------------------------------------------------------------------------------------------------------
  // Step 4. Damping and speeds.
  //
  // Table 6.6 gives the lower bound of ζ for a prestressed deck: 1.0 % at L ≥ 20 m. For spans under 30 m a
  // moving-force analysis may add Δζ (Eq. 6.13), which stands for the vehicle–bridge interaction the moving
  // forces leave out. The speeds run from 40 m/s to 1.2 × the line speed, every 5 km/h, refined around each
  // predicted resonance v = n₀·D/i of the HSLM-A coach lengths D.
  // ---------------------------------------------------------------------------------------------------------
  const eurocode::DesignDamping damping =
      eurocode::design_damping(eurocode::BridgeType::prestressed_concrete, L, eurocode::AnalysisKind::moving_force);
  eurocode::SpeedRangeOptions so;
  so.max_line_speed_m_per_s = 300 / 3.6;
  so.frequencies_hz = {n0};
  so.wavelengths_m = eurocode::hslm_a_wavelengths_m();
  const eurocode::SpeedRange speeds = eurocode::design_speed_range(so);
  std::printf("Step 4. ζ = %.2f %% (Table 6.6) + Δζ %.3f %% = %.3f %%; %zu speeds from %.0f to %.0f km/h\n",
              100 * damping.structural_ratio, 100 * damping.additional_ratio, 100 * damping.total_ratio,
              speeds.speeds_m_per_s.size(), 3.6 * speeds.min_m_per_s, 3.6 * speeds.max_m_per_s);

  // ---------------------------------------------------------------------------------------------------------
  // Step 5. The HSLM-A envelope.
  //
  // The modal solver keeps the bridge's modes up to max(30 Hz, 1.5 n₀, n₃) — that cut-off is the code's
  // frequency limit for deck acceleration — and integrates each mode exactly for forces that vary linearly
  // over a time step. Ten trains × all speeds take well under a second. (The verification manual checks this
  // solver against the FE Newmark solver and against an independent modal computation.)
  // ---------------------------------------------------------------------------------------------------------
  eurocode::ModalBasisOptions bo;
  bo.damping_ratio = damping.total_ratio;
  const eurocode::ModalBasis basis = eurocode::build_modal_basis(model, bo);
  eurocode::EnvelopeOptions eo;
  eo.trains = eurocode::hslm_a_envelope_trains();
  eo.speeds_m_per_s = speeds.speeds_m_per_s;
  eo.run.sections_m = eurocode::deck_sections(bridge, 8);  // every L/8 inside the span
  const eurocode::EnvelopeResult envelope = eurocode::run_modal_envelope(basis, eo);
  std::printf("Step 5. %d modes up to %.1f Hz; %zu passages in %.2f s\n", basis.n_modes(), basis.cutoff_hz, envelope.cases.size(),
              envelope.wall_time_s);

  // ---------------------------------------------------------------------------------------------------------
  // Step 6. Verdicts.
  //
  // design_checks turns the envelope into the EN 1990 A2 / EN 1991-2 verdicts: deck acceleration (3.5 m/s²
  // on ballast), the dynamic factor of Eq. 6.15 from displacements and moments, deflection L/600 and end
  // rotation under LM71 × Φ, and the checks a planar model cannot make (deck twist, lateral behaviour),
  // which it lists rather than forgets. Every verdict names its clause and its governing train and speed.
  // ---------------------------------------------------------------------------------------------------------
  eurocode::DesignCheckInput ci;
  ci.determinant_length_m = L;  // LΦ of a simple span (Table 6.2)
  const std::vector<eurocode::Verdict> verdicts = eurocode::design_checks(basis, envelope, ci);
  std::printf("Step 6. Verdicts (* = limit unverified against the standard):\n");
  bool all_pass = true;
  for (const auto& v : verdicts) {
    if (v.status == eurocode::CheckStatus::not_checkable_in_planar_model) {
      std::printf("        %-38s not checkable in a planar model\n", v.id.c_str());
      continue;
    }
    // Eq. 6.15 is information (which design effect governs), never pass/fail (EN 1991-2 6.4.6.5).
    const bool info = v.status == eurocode::CheckStatus::info;
    const bool pass = v.status == eurocode::CheckStatus::pass;
    all_pass = all_pass && (pass || info);
    std::printf("        %-38s %10.4g %s vs %.4g%s  (%5.1f %%)  %s", v.id.c_str(), v.value, v.unit.c_str(), v.limit,
                v.limit_unverified ? "*" : "", 100 * v.utilisation,
                info   ? "info"
                : pass ? "pass"
                       : "FAIL");
    if (v.governing) std::printf("  [%s at %.0f km/h]", v.governing->train.c_str(), 3.6 * v.governing->speed_m_per_s);
    std::printf("\n");
  }
  std::printf("Verdict: the bridge %s the dynamic checks that a planar model can make.\n", all_pass ? "PASSES" : "FAILS");
  if (all_pass) return 0;

  // ---------------------------------------------------------------------------------------------------------
  // Step 7. What would make it pass?
  //
  // The deck fails on acceleration: HSLM-A2 (coach length D = 19 m) resonates at v = n₀·D ≈ 365 km/h, at the
  // top of the speed range (1.2 × 300 km/h). Stiffness alone is not enough — with 1.8 × EI (n₀ = 7.15 Hz) the
  // first resonances leave the range but the second ones, v = n₀·D/2, still give 5 m/s² on this light deck.
  // A deeper section (depth × ≈1.5, so I × ≈3.2) that is also heavier (μ × 1.3) raises n₀ to 8.4 Hz, just
  // under the upper limit of Figure 6.10 (8.53 Hz at 25 m, where the chart's assumptions end), and the extra
  // mass lowers the acceleration at the remaining resonances. We repeat steps 2, 5 and 6.
  // ---------------------------------------------------------------------------------------------------------
  BridgeInput deeper = bridge;
  deeper.EI_Nm2 = {3.2 * bridge.EI_Nm2[0]};
  deeper.mass_kg_per_m = {1.3 * bridge.mass_kg_per_m[0]};
  const StructureModel model2 = StructureModel::build(deeper, std::nullopt);
  const eurocode::ModalBasis basis2 = eurocode::build_modal_basis(model2, bo);
  eurocode::SpeedRangeOptions so2 = so;
  so2.frequencies_hz = {basis2.n0_hz};  // refine around the new resonances
  eo.speeds_m_per_s = eurocode::design_speed_range(so2).speeds_m_per_s;
  const eurocode::EnvelopeResult envelope2 = eurocode::run_modal_envelope(basis2, eo);
  const std::vector<eurocode::Verdict> verdicts2 = eurocode::design_checks(basis2, envelope2, ci);
  bool all_pass2 = true;
  std::printf("Step 7. EI × 3.2, μ × 1.3: n0 = %.2f Hz (%s on Figure 6.10)\n", basis2.n0_hz,
              eurocode::to_string(eurocode::assess_first_frequency(L, basis2.n0_hz).position));
  for (const auto& v : verdicts2) {
    if (v.status == eurocode::CheckStatus::not_checkable_in_planar_model) continue;
    const bool info = v.status == eurocode::CheckStatus::info;
    all_pass2 = all_pass2 && (info || v.status == eurocode::CheckStatus::pass);
    std::printf("        %-38s %10.4g %s vs %.4g%s  (%5.1f %%)  %s\n", v.id.c_str(), v.value, v.unit.c_str(), v.limit,
                v.limit_unverified ? "*" : "", 100 * v.utilisation,
                info                                      ? "info"
                : v.status == eurocode::CheckStatus::pass ? "pass"
                                                          : "FAIL");
  }
  std::printf("Verdict with the deeper deck: the bridge %s the dynamic checks that a planar model can make.\n",
              all_pass2 ? "PASSES" : "FAILS");
  return all_pass2 ? 0 : 1;
}
