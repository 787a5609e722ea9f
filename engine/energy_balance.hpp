#pragma once
// The energy balance of a coupled passage (docs/interaction.md, "Energy balance"): over the passage,
//   input = Δkinetic + Δstrain + dissipated + numerical,
// input the work of gravity on the train and of the moving contact (the wheels follow the deflected,
// irregular rail: P (ż − N·q̇) per wheel), kinetic and strain of structure, vehicles and wheels (the primary
// springs as ½ k (z_b − z_w)²), dissipated the work of every dashpot and of the Rayleigh damping. Each term
// is accumulated with the trapezoidal rule's own quadrature (mean forces times the step's increment), for
// which the average-acceleration scheme satisfies the balance of a time-invariant subsystem exactly:
// `numerical` is then what the discretisation of the moving contact adds (> 0 dissipated, < 0 created).

namespace viaduct {

struct EnergyBalance {
  bool computed = false;
  double input_J = 0.0;        // gravity + moving-contact work since t = 0
  double gravity_J = 0.0;      // of which gravity
  double kinetic_J = 0.0;      // change since t = 0 (the passage starts at rest)
  double strain_J = 0.0;       // change since t = 0
  double dissipated_J = 0.0;   // dashpots and Rayleigh damping
  double numerical_J = 0.0;    // input − kinetic − strain − dissipated
  double scale_J = 0.0;        // the size the imbalance is measured against (see relative_error)
  double relative_error = 0.0; // |numerical| / scale
  // Largest energy created by the discretisation (−numerical) seen at any checkpoint, and when [J, s].
  double max_created_J = 0.0;
  double max_created_t_s = 0.0;
};

// The passage's energy is out of any physical bound when the discretisation has created more than this
// share of the energy the passage has exchanged (max of |input|, dissipated, kinetic, |strain|) and more
// than the work of the train's weight over 1 cm — a stable scheme dissipates, it never creates. Resolved
// smooth-rail runs create < 0.1 %, unstable ones grow without bound (docs/interaction.md).
inline constexpr double energy_creation_limit = 0.05;

}  // namespace viaduct
