#pragma once
// The energy balance of a coupled passage (docs/interaction.md, "Energy balance and stability"):
//   input = Δkinetic + Δstrain + dissipated + numerical,
// input the work of gravity on the train and of the moving contact (the wheels follow the deflected,
// irregular rail: P (ż − N·q̇) per wheel), kinetic and strain of structure, vehicles and wheels (the
// primary springs as ½ k (z_b − z_w)²).
//
// The structure and the vehicle bodies are time-invariant systems: with the trapezoidal rule their
// discrete energy changes by exactly the work of the forces on them minus their damping. What is not
// exact is the wheels' motion, taken by the chain rule z = N·q + r at each instant rather than advanced
// by the scheme. Summing the identities (the mean force times the step's increment, Δu = dt·ū), the
// imbalance of a step is, per wheel (mass m, primary dashpot c, bogie point z_b),
//   e = m (Δz·z̄̈ − Δż·ż̄) + c (Δz − Δz_b)(ż̄ − Δz/dt),      (bars: means of the step's two ends)
// zero when the wheel moves as the scheme moves a DOF. `numerical` is Σ e: what the discretisation of the
// moving contact adds (< 0 created), attributed to a wheel and computed without a matrix product; the
// dissipated energy follows from the balance at each checkpoint (with γ > ½ it includes the scheme's own
// dissipation of the structure and vehicles, which cannot create energy).

#include <vector>

namespace viaduct {

struct EnergyBalance {
  bool computed = false;
  double input_J = 0.0;         // gravity + moving-contact work since t = 0
  double gravity_J = 0.0;       // of which gravity
  double kinetic_J = 0.0;       // change since t = 0 (the passage starts at rest)
  double strain_J = 0.0;        // change since t = 0
  double dissipated_J = 0.0;    // dashpots and Rayleigh damping (and the scheme's own, for γ > ½)
  double numerical_J = 0.0;     // the moving contact's discretisation: > 0 dissipated, < 0 created
  double scale_J = 0.0;         // the size the imbalance is measured against (see relative_error)
  double relative_error = 0.0;  // |numerical| / scale
  // Largest energy created (−numerical) seen at any checkpoint, and when [J, s].
  double max_created_J = 0.0;
  double max_created_t_s = 0.0;
};

// The bound: a passage whose moving contact has created more than this share of the energy it exchanged
// (max of |input|, dissipated, kinetic, |strain|), and more than the work of the train's weight over
// energy_floor_m, has left the physics (a stable discretisation dissipates). Counted are the wheels' steps
// inside the measured zone, as for the contact extremes: in the end transitions (numerical buffers) the
// wheel enters and leaves the rail, its acceleration jumps from the rail's to the ground's, and a few
// hundred joules appear once per wheel, not growth (docs/interaction.md).
inline constexpr double energy_creation_limit = 0.01;
inline constexpr double energy_floor_m = 1e-4;

// One wheel over one step t_n → t_{n+1}.
struct WheelStep {
  double mass_kg = 0.0, damping_Ns_per_m = 0.0;
  double z0 = 0.0, dz0 = 0.0, ddz0 = 0.0;  // its motion at t_n (chain rule)
  double z1 = 0.0, dz1 = 0.0, ddz1 = 0.0;  // and at t_{n+1}
  double contact0_N = 0.0, contact1_N = 0.0;
  double rail_increment0_m = 0.0;  // N_n·Δq (0 off the rail)
  double rail_increment1_m = 0.0;  // N_{n+1}·Δq
  double bogie_increment_m = 0.0;  // Δz_b of the point its primary suspension holds
  bool measured = true;            // inside the measured zone at both ends of the step
};

class EnergyAccount {
 public:
  // weight_N: the train's weight (the floor of the bound); kinetic, strain: the energies at t = 0.
  EnergyAccount(int n_wheels, double dt, double weight_N, double kinetic0_J, double strain0_J);
  void add_gravity_work(double work_J) { gravity_J_ += work_J; }
  void add_wheel_step(int wheel, const WheelStep& s);
  // The balance at t with the state's kinetic and strain energies; true if the bound is crossed (or the
  // balance is not finite).
  bool checkpoint(double t, double kinetic_J, double strain_J);
  const EnergyBalance& balance() const { return balance_; }
  // The wheel whose steps have created the most energy, and how much [J] (counted steps only).
  int worst_wheel() const;
  double created_by_J(int wheel) const { return -guarded_[static_cast<std::size_t>(wheel)]; }
  double created_J() const;  // by all wheels, counted steps only

 private:
  double dt_, floor_J_, kinetic0_J_, strain0_J_;
  double gravity_J_ = 0.0, contact_J_ = 0.0, numerical_J_ = 0.0;
  std::vector<double> guarded_;  // Σ e per wheel over the steps counted for the bound
  EnergyBalance balance_;
};

}  // namespace viaduct
