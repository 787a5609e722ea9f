#include "engine/simulate.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "input/json_input.hpp"
#include "engine/model_checks.hpp"
#include "engine/modes.hpp"
#include "engine/train_model.hpp"

namespace viaduct {

namespace {
// The deck alone (no track, no damping), as EN 1991-2 §6.4.6 reads n₀ and n₃: its n lowest frequencies.
std::vector<double> bare_deck_frequencies_hz(const BridgeInput& deck, int n) {
  BridgeInput bare_in = deck;
  bare_in.damping_ratio = 0.0;
  const StructureModel bare = StructureModel::build(bare_in, std::nullopt);
  return compute_modes(bare.stiffness(), bare.mass(), std::min(n, bare.n_dofs() - 1)).frequencies_hz;
}
// Each deck's (a viaduct's decks each alone, as they are designed; one deck otherwise).
std::vector<std::vector<double>> each_deck_frequencies_hz(const StructureModel& structure, int n) {
  const BridgeInput& b = structure.bridge_input();
  if (structure.n_decks() == 1) return {bare_deck_frequencies_hz(b, n)};
  std::vector<std::vector<double>> f;
  for (int d = 0; d < structure.n_decks(); ++d) f.push_back(bare_deck_frequencies_hz(deck_alone(b, d), n));
  return f;
}

PassageResult run(const StructureModel& structure, const PassageInput& input, bool keep_history) {
  if (!input.train) return run_moving_force_passage(structure, input, keep_history);
  const TrainModel train = TrainModel::build(*input.train);
  if (!input.interaction) {
    PassageInput forces = input;
    forces.axles = train.static_axle_loads();
    return run_moving_force_passage(structure, forces, keep_history);
  }
  InteractionInput in;
  in.speed_m_per_s = input.speed_m_per_s;
  in.solver = input.solver;
  in.outputs = input.outputs;
  if (input.start_on_track) in.start_x_m = on_track_start_x_m(structure, train);
  if (!input.irregularity_csv.empty()) {
    const IrregularitySamples& csv = input.irregularity;
    in.irregularity = IrregularityProfile(csv.x0_m, csv.dx_m, csv.z_m);
    // Every wheel runs the whole rail: a profile that does not cover it would be a smooth rail in part.
    const BeamMesh& rail = structure.running_beam();
    check_profile_covers_rail(in.irregularity.x_begin(), in.irregularity.x_end(), rail.x_begin(), rail.x_end(),
                              input.irregularity_csv, "/irregularity/csv");
  }
  return run_interaction_passage(structure, train, in, keep_history);
}
}  // namespace

PassageResult simulate_passage(const StructureModel& structure, const PassageInput& input, bool keep_history) {
  // A step of more than a quarter period of the deck's first mode resolves no dynamics at all (dt 0.5 s
  // gave 2 steps and a zero response with exit 0, issue 18). The bare deck's n0 (the highest).
  double n0 = 0.0;  // of a viaduct, its stiffest deck's
  for (const auto& f : each_deck_frequencies_hz(structure, 1)) n0 = std::max(n0, f.front());
  check_step_resolves_bridge(input.solver.dt_s, n0, "/solver/dt_s");
  PassageResult r = run(structure, input, keep_history);
  r.warnings = passage_warnings(structure, input, r);
  return r;
}

std::vector<std::string> passage_warnings(const StructureModel& structure, const PassageInput& input, const PassageResult& result,
                                          const std::string& solver_pointer) {
  std::vector<std::string> w;
  // Bare-bridge frequencies n₀ and n₃ (the deck alone, as EN 1991-2 §6.4.6 reads them).
  const BridgeInput& bare_in = structure.bridge_input();
  double f_cut = 0.0;  // a viaduct's: the highest of its decks'
  for (const auto& f : each_deck_frequencies_hz(structure, 3)) {
    const double n0 = f.front(), n3 = f.back();
    f_cut = std::max(f_cut, std::max({30.0, 1.5 * n0, n3}));  // EN 1990 A2.4.4.2.1(4)P
  }
  // The measured convergence rule (issue 38, docs/engine.md "Time step"): 1 ms read a deck on elastic
  // bearings 7.6 % high at 300 km/h under the former 1/(10·f_cut) rule, silently.
  if (input.solver.dt_s > fe_step_s(f_cut) * (1 + 1e-9))
    w.push_back(solver_pointer + "/dt_s = " + format_number(input.solver.dt_s) + " s is coarser than 1/(" +
                format_number(steps_per_cutoff_period) + "·f_cut) = " + format_number(fe_step_s(f_cut)) +
                " s for f_cut = " + format_number(f_cut) +
                " Hz (EN 1990 A2.4.4.2.1(4)P): the deck acceleration up to the cut-off is not converged to 1 % "
                "(omit dt_s to have it chosen)");
  // Highest half-wave number below f_cut on each span, as if simply supported: k² n₁(span) ≤ f_cut.
  for (std::size_t s = 0; s < bare_in.spans_m.size(); ++s) {
    const double L = bare_in.spans_m[s];
    const double n1 = M_PI / (2 * L * L) * std::sqrt(bare_in.EI_Nm2[s] / bare_in.mass_kg_per_m[s]);
    const int k = std::max(1, static_cast<int>(std::floor(std::sqrt(f_cut / n1))));
    if (bare_in.element_m > L / (2.0 * k))
      w.push_back("/bridge/element_m = " + format_number(bare_in.element_m) + " m is too coarse for span " +
                  std::to_string(s + 1) + ": its modes up to " + format_number(f_cut) + " Hz have " + std::to_string(k) +
                  " half-waves; use at most " + format_number(L / (2.0 * k)) + " m (two elements per half-wave)");
  }
  if (input.train && input.interaction && structure.has_track() && !input.start_on_track) {
    const TrainModel train = TrainModel::build(*input.train);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(train.stiffness()),
                                                                 Eigen::MatrixXd(train.mass()));
    const double f_vehicle = std::sqrt(std::max(0.0, es.eigenvalues()[0])) / (2 * M_PI);
    const double needed = input.speed_m_per_s / f_vehicle;
    const double approach = structure.track_input()->approach_m;
    if (f_vehicle > 0 && approach < needed)
      w.push_back("/track/approach_m = " + format_number(approach) +
                  " m is shorter than one period of the slowest vehicle mode (" + format_number(f_vehicle) +
                  " Hz) at this speed (" + format_number(needed) +
                  " m): the entry transient has not decayed when the train reaches the bridge");
  }
  if (result.contact_loss.occurred)
    w.push_back("tensile contact force " + format_number(result.contact_loss.force_N) + " N at wheel " +
                std::to_string(result.contact_loss.wheel) + ", t = " + format_number(result.contact_loss.t_s) +
                " s: rigid contact would have separated");
  return w;
}

}  // namespace viaduct
