// The coupled vehicle–structure solver against an independent modal solution, and the multibody vehicle's
// natural frequencies against the closed forms of its sub-systems.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "engine/coupled_passage.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"
#include "verification/groups.hpp"
#include "verification/reference.hpp"

namespace viaduct::verification {
namespace {

VehicleInput sprung_mass(double body_kg, double wheel_kg, double k, double c) {
  VehicleInput v;
  v.kind = VehicleInput::Kind::sprung_mass;
  v.name = "sprung mass";
  v.body_mass_kg = body_kg;
  v.wheelset_mass_kg = wheel_kg;
  v.primary_stiffness_N_per_m = k;
  v.primary_damping_Ns_per_m = c;
  return v;
}

CaseResult sprung_mass_case() {
  CaseResult r;
  r.purpose =
      "A sprung mass (20 t body on 2 MN/m, 20 kN·s/m over a wheel in rigid contact) crossing a 20 m simply "
      "supported beam: the coupled FE solver (wheel inertia, Coriolis and centripetal terms, condensed vehicle, "
      "Sherman–Morrison–Woodbury) against a solution that shares none of its code.";
  r.reference =
      "Independent modal solution: 12 sine modes plus the body, the wheel's inertia, Coriolis and centripetal "
      "terms written out, classical RK4 at h = 2e-5 s (ported from tests/engine/test_interaction.cpp).";
  r.source =
      "Moving-oscillator problem as in Frýba (1999) Ch. 5 / Yang, Yau & Wu (2004) Vehicle–Bridge Interaction "
      "Dynamics §2 (equations derived here)";
  const double L = 20.0, EI = 8e10, mu = 14000.0;
  Plot p{"Mid-span deflection under a crossing sprung mass (v = 30 m/s)", "t [s]", "w(L/2) [mm]"};
  for (auto [mw, v, dt] : {std::tuple{2000.0, 30.0, 2e-4}, std::tuple{10000.0, 60.0, 1e-4}}) {
    const double mb = 20000, k = 2e6, c = 2e4;
    const auto ref = reference::sprung_mass_modal_rk4(L, EI, mu, mb, mw, k, c, v, 12, 2e-5);
    BridgeInput b;
    b.spans_m = {L};
    b.EI_Nm2 = {EI};
    b.mass_kg_per_m = {mu};
    b.element_m = 0.5;
    const StructureModel s = StructureModel::build(b, std::nullopt);
    const TrainModel t = TrainModel::build({"t", "", {sprung_mass(mb, mw, k, c)}});
    InteractionInput in;
    in.speed_m_per_s = v;
    in.solver.dt_s = dt;
    in.outputs.sections_m = {L / 2};
    const PassageResult fe = run_interaction_passage(s, t, in, true);
    const std::string tag =
        " (wheel " + std::to_string(static_cast<int>(mw / 1000)) + " t, " + std::to_string(static_cast<int>(v)) + " m/s)";
    add_check(r, "max |w(L/2)| [mm]" + tag, 1e3 * fe.sections[0].max_abs_displacement_m, 1e3 * ref.max_abs_midspan_w_m, 0.01);
    if (mw == 2000.0) {
      add_check(r, "max |body acceleration| [m/s²]" + tag, fe.vehicles[0].max_abs_body_acceleration_ms2, ref.max_abs_body_a_ms2,
                0.01);
      const auto& h = fe.history;
      const std::size_t nc = h.columns.size();
      std::size_t iw = 1;
      for (std::size_t col = 0; col < nc; ++col)
        if (h.columns[col].rfind("w_m@", 0) == 0) iw = col;
      Curve cf{"FE coupled solver (engine)"}, cr{"independent modal RK4", true};
      for (std::size_t row = 0; row < h.n_rows(); row += 10)
        cf.x.push_back(h.values[row * nc]), cf.y.push_back(1e3 * h.values[row * nc + iw]);
      for (std::size_t i = 0; i < ref.t_s.size(); ++i) cr.x.push_back(ref.t_s[i]), cr.y.push_back(1e3 * ref.midspan_w_m[i]);
      p.curves = {cf, cr};
    }
    add_check(r, "contact kept (1 = no tensile contact force)" + tag, fe.contact_loss.occurred ? 0.0 : 1.0, 1.0, 0.0,
              Criterion::absolute);
  }
  r.plots.push_back(p);
  return r;
}

std::vector<double> two_dof_hz(const Eigen::Matrix2d& K, const Eigen::Matrix2d& M) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(K, M);
  return {std::sqrt(es.eigenvalues()[0]) / (2 * M_PI), std::sqrt(es.eigenvalues()[1]) / (2 * M_PI)};
}

CaseResult manchester_frequencies() {
  CaseResult r;
  r.purpose =
      "Natural frequencies of the 10-DOF planar Manchester benchmark coach on rigid track (6 DOFs: body bounce "
      "and pitch, two bogies' bounce and pitch), as the engine's train assembly builds it.";
  r.reference =
      "Closed forms of the uncoupled sub-systems of a symmetric car: bounce (body z with both bogies in phase, "
      "2×2), pitch (body θ with the bogies in antiphase, 2×2), and each bogie pitching on its primary springs, "
      "ω² = 2k₁(w/2)²/I_g. NOT the published frequencies of the benchmark: Iwnicki (1998) gives the vehicle "
      "data (used here), but its table of natural frequencies was not found (search of the stored pages, "
      "2026-12).";
  r.source =
      "Vehicle data: Iwnicki S. (1998), The Manchester Benchmarks for Rail Vehicle Simulation, Vehicle System "
      "Dynamics 30:295, via TTB-2D TrainProp (fact sheet §4.2 [V]); sub-system equations derived here";
  const VehicleInput v = vehicle_preset("manchester");
  const TrainModel t = TrainModel::build({"one car", "", {v}});
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(t.stiffness()), Eigen::MatrixXd(t.mass()));
  std::vector<double> fe;
  for (int k = 0; k < es.eigenvalues().size(); ++k) fe.push_back(std::sqrt(es.eigenvalues()[k]) / (2 * M_PI));
  // Independent values from the published data (fact sheet §4.2, ×2 for the planar model as TTB-2D does).
  const double mb = 32000, Ib = 1.97e6, mg = 2615, Ig = 1476, k1 = 1.2e6 * 2, k2 = 430e3 * 2, a = 19.0 / 2, w = 2.56;
  Eigen::Matrix2d Kb, Mb, Kp, Mp;
  Kb << 2 * k2, -2 * k2, -2 * k2, 2 * k2 + 4 * k1;
  Mb << mb, 0, 0, 2 * mg;
  Kp << 2 * k2 * a * a, -2 * k2 * a, -2 * k2 * a, 2 * k2 + 4 * k1;
  Mp << Ib, 0, 0, 2 * mg;
  const auto bounce = two_dof_hz(Kb, Mb), pitch = two_dof_hz(Kp, Mp);
  const double bogie_pitch = std::sqrt(2 * k1 * std::pow(w / 2, 2) / Ig) / (2 * M_PI);
  std::vector<std::pair<std::string, double>> expected = {{"body bounce", bounce[0]},
                                                          {"body pitch", pitch[0]},
                                                          {"bogie bounce (in phase)", bounce[1]},
                                                          {"bogie bounce (antiphase)", pitch[1]},
                                                          {"bogie pitch", bogie_pitch},
                                                          {"bogie pitch", bogie_pitch}};
  std::sort(expected.begin(), expected.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
  add_check(r, "number of DOFs of one car", t.n_dofs(), 6, 0, Criterion::absolute);
  for (std::size_t k = 0; k < expected.size() && k < fe.size(); ++k)
    add_check(r, "mode " + std::to_string(k + 1) + ": " + expected[k].first + " [Hz]", fe[k], expected[k].second, 1e-6);
  r.note =
      "The preset's data agree with the fact sheet's Manchester row (checked by the reference using the published "
      "numbers directly, not the preset).";
  return r;
}

}  // namespace

std::vector<VerificationCase> interaction_cases() {
  return {
      {"interaction.sprung_mass", "Sprung mass crossing a beam: coupled FE vs independent modal RK4",
       "Vehicle–bridge interaction", false, sprung_mass_case},
      {"vehicle.manchester_frequencies", "Manchester benchmark coach: natural frequencies", "Vehicle–bridge interaction", false,
       manchester_frequencies},
  };
}

}  // namespace viaduct::verification
