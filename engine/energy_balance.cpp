#include "engine/energy_balance.hpp"

#include <algorithm>
#include <cmath>

#include "engine/train_model.hpp"  // standard_gravity

namespace viaduct {

EnergyAccount::EnergyAccount(int n_wheels, double dt, double weight_N, double kinetic0_J, double strain0_J)
    : dt_(dt),
      floor_J_(weight_N * energy_floor_m),
      kinetic0_J_(kinetic0_J),
      strain0_J_(strain0_J),
      guarded_(static_cast<std::size_t>(n_wheels), 0.0) {}

void EnergyAccount::add_wheel_step(int wheel, const WheelStep& s) {
  const double dz = s.z1 - s.z0, ddz = s.dz1 - s.dz0;
  const double v_mean = 0.5 * (s.dz0 + s.dz1), a_mean = 0.5 * (s.ddz0 + s.ddz1);
  gravity_J_ -= s.mass_kg * standard_gravity * dz;
  contact_J_ += 0.5 * (s.contact0_N * (dz - s.rail_increment0_m) + s.contact1_N * (dz - s.rail_increment1_m));
  const double e =
      s.mass_kg * (dz * a_mean - ddz * v_mean) + s.damping_Ns_per_m * (dz - s.bogie_increment_m) * (v_mean - dz / dt_);
  numerical_J_ += e;
  if (s.measured) guarded_[static_cast<std::size_t>(wheel)] += e;
}

bool EnergyAccount::checkpoint(double t, double kinetic_J, double strain_J) {
  EnergyBalance& b = balance_;
  b.computed = true;
  b.gravity_J = gravity_J_;
  b.input_J = gravity_J_ + contact_J_;
  b.kinetic_J = kinetic_J - kinetic0_J_;
  b.strain_J = strain_J - strain0_J_;
  b.numerical_J = numerical_J_;
  b.dissipated_J = b.input_J - b.kinetic_J - b.strain_J - b.numerical_J;
  b.scale_J = std::max({std::abs(b.input_J), std::abs(b.dissipated_J), std::abs(b.kinetic_J), std::abs(b.strain_J), floor_J_});
  b.relative_error = std::abs(b.numerical_J) / b.scale_J;
  if (-b.numerical_J > b.max_created_J) {
    b.max_created_J = -b.numerical_J;
    b.max_created_t_s = t;
  }
  const double created = created_J();
  return !std::isfinite(b.numerical_J) || !std::isfinite(b.dissipated_J) ||
         (created > energy_creation_limit * b.scale_J && created > floor_J_);
}

int EnergyAccount::worst_wheel() const {
  if (guarded_.empty()) return -1;
  return static_cast<int>(std::min_element(guarded_.begin(), guarded_.end()) - guarded_.begin());
}

double EnergyAccount::created_J() const {
  double s = 0.0;
  for (double e : guarded_) s -= e;
  return s;
}

}  // namespace viaduct
