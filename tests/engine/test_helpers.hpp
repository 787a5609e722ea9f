#pragma once
// Small builders shared by the engine tests (inputs only: every expected value is computed in the test).
#include "engine/model_input.hpp"
#include "engine/vehicle.hpp"

namespace viaduct::test {

inline BridgeInput simply_supported(double L, double EI, double mu, double element_m, double zeta = 0.0) {
  BridgeInput b;
  b.spans_m = {L};
  b.EI_Nm2 = {EI};
  b.mass_kg_per_m = {mu};
  b.damping_ratio = zeta;
  b.element_m = element_m;
  return b;
}

// A body on a primary spring and dashpot over one wheel (one axle).
inline VehicleInput sprung_mass(double body_kg, double wheel_kg, double k, double c) {
  VehicleInput v;
  v.kind = VehicleInput::Kind::sprung_mass;
  v.name = "sprung mass";
  v.body_mass_kg = body_kg;
  v.wheelset_mass_kg = wheel_kg;
  v.primary_stiffness_N_per_m = k;
  v.primary_damping_Ns_per_m = c;
  return v;
}

}  // namespace viaduct::test
