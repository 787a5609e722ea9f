#pragma once

#include <exception>
// One train passage over the structure as moving forces (no vehicle–structure interaction): each axle's
// static load enters through the Hermite shape functions of the running-beam element it stands on, and
// nothing while it is off the model. Newmark-β with the effective matrix factorised once.

#include <string>
#include <vector>

#include "engine/energy_balance.hpp"
#include "engine/model_input.hpp"
#include "engine/structure.hpp"

namespace viaduct {

struct SectionExtremes {
  double x_m = 0.0;
  double max_abs_displacement_m = 0.0;
  double min_displacement_m = 0.0;  // most downward (w is positive upwards)
  double max_abs_velocity_ms = 0.0;
  double max_abs_acceleration_ms2 = 0.0;
  double max_abs_bending_moment_Nm = 0.0;
  double max_bending_moment_Nm = 0.0;  // sagging
  double min_bending_moment_Nm = 0.0;  // hogging
  // OutputRequest::shear (issue 39 item 3): max |V| on each side of the section (equal inside an element;
  // at a node the jump between them is the point load or the support's reaction there) and the greater.
  double max_abs_shear_left_N = 0.0, max_abs_shear_right_N = 0.0, max_abs_shear_N = 0.0;
};

// OutputRequest::reactions: a support's vertical force on the deck (N, upward positive) over the passage;
// min < 0 is uplift (the live load's, no permanent load in the model).
struct SupportExtremes {
  double x_m = 0.0;
  double max_reaction_N = 0.0;
  double min_reaction_N = 0.0;
};

// Time histories as a table: column names carry units; one row per kept step, first column t_s.
struct History {
  std::vector<std::string> columns;
  std::vector<double> values;  // row-major, columns.size() per row
  std::size_t n_rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
};

// Vehicle responses of an interaction passage (seed §2.5: contact forces are part of the solution).
struct VehicleExtremes {
  std::string name;
  double max_abs_body_acceleration_ms2 = 0.0;
  double max_abs_bogie_acceleration_ms2 = 0.0;  // over the bogies the vehicle owns
  double min_contact_force_N = 0.0;
  double max_contact_force_N = 0.0;
  double max_unloading_ratio = 0.0;  // max over its wheels of (Q₀ − Q_min)/Q₀, Q₀ the static wheel load
};

// Rigid contact cannot lose contact: a tensile contact force means the result is physically suspect.
// One wheel's contact-force extremes over the measured zone (on the running beam, outside its end
// transitions: the same zone as VehicleExtremes). 0, 0 if the wheel never entered it.
struct WheelExtremes {
  double min_contact_force_N = 0.0;
  double max_contact_force_N = 0.0;
};

struct ContactLoss {
  bool occurred = false;
  double t_s = 0.0;
  int wheel = -1;
  double force_N = 0.0;  // the first tensile value found
};

struct PassageResult {
  std::string analysis = "moving_forces";  // or "interaction"
  int dofs = 0;
  int steps = 0;
  double dt_s = 0.0;
  SolverSettings solver;  // the scheme the passage ran with (summary.json "time_integration")
  double duration_s = 0.0;
  double speed_m_per_s = 0.0;
  RayleighFit rayleigh;
  std::vector<SectionExtremes> sections;
  std::vector<SectionExtremes> rail_sections;  // displacement fields only
  // A deck with torsion (issue 40): max over the passage and every 3 m window [x, x + 3 m] on one deck of
  // |φ(x + 3 m) − φ(x)| (rad; the rails' twist over 3 m is the gauge times it), and that window's x. 0 on a
  // planar deck.
  double max_twist_3m_rad = 0.0, max_twist_3m_x_m = 0.0;
  std::vector<SupportExtremes> supports;  // OutputRequest::reactions only, supports_of order
  bool shear = false;                     // OutputRequest::shear was asked: the sections' shear fields hold it
  std::vector<VehicleExtremes> vehicles;  // interaction passages only
  std::vector<WheelExtremes> wheels;      // interaction passages only, in running order
  ContactLoss contact_loss;
  EnergyBalance energy;  // interaction passages only (engine/energy_balance.hpp)
  // Numerical guards (simulate.hpp): dt too coarse, mesh too coarse, approach too short, tensile contact.
  std::vector<std::string> warnings;
  History history;
  double wall_time_s = 0.0;
};

// The time for the whole train to cross the running beam (leading axle enters at its left end, last axle
// leaves at its right end).
double passage_duration_s(const StructureModel& model, const std::vector<Axle>& axles, double speed_m_per_s);

// Adds −P·N(x) for every axle on the running beam when the leading axle is at x_lead.
void add_axle_loads(const StructureModel& model, const std::vector<Axle>& axles, double x_lead, Eigen::VectorXd& f);
// The same into one column of interleaved vectors: entry p at f[p · stride].
void add_axle_loads(const StructureModel& model, const std::vector<Axle>& axles, double x_lead, double* f, int stride);

// Static displacement K u = f (CHOLMOD).
Eigen::VectorXd static_displacement(const StructureModel& model, const Eigen::VectorXd& f);

// Validates the request against the model (sections on the bridge, speed > 0, …): std::invalid_argument.
PassageResult run_moving_force_passage(const StructureModel& model, const PassageInput& input, bool keep_history = true);

// k moving-force passages on one model with one time step and scheme, whatever their trains and
// speeds, advanced together (issue 20): one factor, the substitutions with k interleaved right-hand
// sides; a case that ends earlier stops contributing. Each case is bit for bit what
// run_moving_force_passage gives it alone. A case that diverges gets its exception in `error`; input
// errors (a speed ≤ 0, no axle, outputs outside the model, schemes that differ) are thrown.
struct MovingForceOutcome {
  PassageResult result;
  std::exception_ptr error;  // null: result holds the passage
};
std::vector<MovingForceOutcome> run_moving_force_passages(const StructureModel& model, const std::vector<PassageInput>& inputs,
                                                          bool keep_history = true);

}  // namespace viaduct
