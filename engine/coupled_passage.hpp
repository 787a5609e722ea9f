#pragma once
// The coupled train–track–bridge passage (seed §2.5, Eq. 4): vehicles and structure in one system, the
// wheels merged into the running beam by rigid contact through the Hermite shape functions N of the
// element under each wheel. For wheel j at x_j = x_lead(t) − offset_j, moving at constant v:
//   z_j = N·q + r,   ż_j = N·q̇ + v N'·q + v r',   z̈_j = N·q̈ + 2v N'·q̇ + v² N''·q + v² r''
// (the inertial, Coriolis 2vN' and centripetal v²N'' terms), and the contact force is
//   P_j = m_j (z̈_j + g) − f_j,   f_j = k_j (z_bogie − z_j) + c_j (ż_bogie − ż_j)   (upwards on the wheel).
// Wheels off the running beam roll on rigid ground (z_j = r).
//
// Solution: each Newmark step solves the coupled step matrix exactly. The vehicle block A_VV is constant
// and factorised once; condensing it leaves the constant track–bridge matrix A₀ = K + a₀M + a₁C plus a
// term of rank r = wheels on the model (each wheel's own inertia, Coriolis, centripetal and suspension
// terms, and the couplings between wheels through the vehicles). A₀ is factorised once per passage and the
// rank-r term applied exactly by the Sherman–Morrison–Woodbury identity: two solves with the constant
// factor and an r × r system per step, whose entries of A₀⁻¹ come from elimination-tree paths.
// Details and the choice against re-analysing the whole system: docs/interaction.md.

#include <exception>
#include <functional>
#include <vector>
#include <limits>

#include "engine/irregularity.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"

namespace viaduct {

struct InteractionInput {
  double speed_m_per_s = 0.0;
  SolverSettings solver;
  OutputRequest outputs;
  IrregularityProfile irregularity;  // default: smooth
  // Where the leading wheel starts; default (NaN) the running beam's left end.
  double start_x_m = std::numeric_limits<double>::quiet_NaN();
  // Simulated time; default (NaN) until the last wheel leaves the running beam, plus free vibration.
  double duration_s = std::numeric_limits<double>::quiet_NaN();
  // Added to the static equilibrium's zero velocity of the structure (verification: a release test).
  Eigen::VectorXd initial_structure_velocity;
  // Benchmarks and tests only: assemble, analyse and factorise the whole coupled system every step (the
  // published Matlab models' method: UMFPACK, as MATLAB's backslash) instead of the constant factor and Woodbury update.
  bool reference_rebuild_every_step = false;
  // Called after every step with (t, u_S, u̇_S, u_V, u̇_V): custom outputs and verification.
  std::function<void(double, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&)>
      observer;
};

PassageResult run_interaction_passage(const StructureModel& structure, const TrainModel& train, const InteractionInput& input,
                                      bool keep_history = true);

// k passages of one train at one speed that differ only in their irregularity (and observer or initial
// velocity) advanced together (issue 20): the wheel places, the step matrix, its factor and the Woodbury
// system are computed once per step for all of them, the substitutions run with k right-hand sides.
// Each case comes out bit for bit as run_interaction_passage gives it alone. A case that fails or
// diverges gets its exception in `error` and leaves the block; the others go on. An input error of the
// block (speeds, solvers, starts or durations that differ; outputs that do not exist) is thrown.
struct InteractionOutcome {
  PassageResult result;
  std::exception_ptr error;  // null: result holds the passage
};
std::vector<InteractionOutcome> run_interaction_passages(const StructureModel& structure, const TrainModel& train,
                                                         const std::vector<InteractionInput>& inputs, bool keep_history = true);

// "start": "on_track" (docs/interaction.md): the whole train stands on the rail at t = 0, as the published
// TTB models start, its leading wheel approach_m before the bridge and its last wheel where the
// approach's end transition ends; no wheel enters during the passage. The rail before the bridge that
// needs (approach_m + train length + transition), and the leading wheel's start on it.
double on_track_approach_m(const TrackInput& track, double train_length_m);
double on_track_start_x_m(const StructureModel& structure, const TrainModel& train);

// Static equilibrium of the coupled system with the leading wheel at x_lead (v = 0): structure and
// vehicle displacements. Also the wheels' contact forces.
struct CoupledStatics {
  Eigen::VectorXd structure, vehicles;
  std::vector<double> contact_force_N;
};
CoupledStatics coupled_static_equilibrium(const StructureModel& structure, const TrainModel& train, double x_lead,
                                          const IrregularityProfile& irregularity = {});

// The whole coupled Newmark step matrix [A_SS A_SV; A_VS A_VV] (structure DOFs first, then vehicle DOFs)
// with the leading wheel at x_lead, at the given speed: what a direct method would factorise each step
// (benchmarks: the floor of a step; tests: the reference for the Woodbury solution).
SparseMatrix coupled_step_matrix(const StructureModel& structure, const TrainModel& train, double x_lead, double speed_m_per_s,
                                 const SolverSettings& solver);

// Modes of the structure with the train parked (v = 0), leading wheel at x_lead. The assembled symmetric
// system: structure DOFs first, then vehicle DOFs.
struct ParkedModes {
  std::vector<double> frequencies_hz;
  std::vector<double> bridge_mass_fraction;  // share of each mode's kinetic energy in the deck
  int first_bridge_mode = -1;                // lowest mode with bridge_mass_fraction > 1/2
};
ParkedModes parked_train_modes(const StructureModel& structure, const TrainModel& train, double x_lead, int n_modes);

// Frýba's concentrated-mass estimate (Rayleigh quotient with the unloaded mode shape) of the first
// bridge-dominated frequency with the train's axle masses (static load / g) lumped at the wheels:
// f = f₀ / √(1 + Σ m_j φ(x_j)²), φ M-normalised. On a simply supported beam with one mass M this is
// f₀ / √(1 + 2M/(μL)·sin²(πx/L)) (Frýba 1996).
double concentrated_mass_frequency_hz(const StructureModel& structure, const TrainModel& train, double x_lead);

}  // namespace viaduct
