#pragma once
// A train assembled into matrices: the vehicle block of the seed's Eq. 4 (M_V, C_V, K_V) over the DOFs of
// car bodies and bogies, and the wheels, whose vertical motion is not a DOF of its own: with rigid
// contact it follows the rail (merged into the track block by the coupled solver).

#include <Eigen/Sparse>
#include <array>
#include <string>
#include <vector>

#include "engine/model_input.hpp"
#include "engine/vehicle.hpp"

namespace viaduct {

// A point of a vehicle as a combination of vehicle DOFs: z_point = Σ weight·q_v[dof].
struct VehiclePoint {
  std::array<int, 2> dof{-1, -1};
  std::array<double, 2> weight{0.0, 0.0};
};

struct Wheel {
  int vehicle = 0;        // index into TrainModel::vehicles
  double offset_m = 0.0;  // behind the train's leading wheel
  double mass_kg = 0.0;   // wheelset
  double primary_stiffness_N_per_m = 0.0;
  double primary_damping_Ns_per_m = 0.0;
  VehiclePoint attachment;     // the bogie (or body) point above the wheel
  double static_load_N = 0.0;  // contact force in static equilibrium on a rigid, smooth track
};

struct VehicleDofs {
  std::string name;
  VehicleRole role = VehicleRole::passenger;
  int body_z = -1, body_pitch = -1;  // body_pitch −1 for a sprung mass
  std::vector<int> bogie_z;          // bogies this vehicle owns (a shared Jacobs bogie belongs to the front car)
  std::vector<int> bogie_pitch;
  double mass_kg = 0.0;  // body + owned bogies + owned wheelsets
};

class TrainModel {
 public:
  // Throws std::invalid_argument naming the vehicle and the quantity for non-physical input.
  static TrainModel build(const TrainInput& train);

  const std::string& name() const { return name_; }
  int n_dofs() const { return n_dofs_; }
  const Eigen::SparseMatrix<double>& mass() const { return M_; }
  // Internal suspensions plus the primary springs/dashpots to the wheels, with the wheel side held fixed.
  const Eigen::SparseMatrix<double>& stiffness() const { return K_; }
  const Eigen::SparseMatrix<double>& damping() const { return C_; }
  const Eigen::VectorXd& gravity_force() const { return gravity_; }  // on the vehicle DOFs, N
  const std::vector<Wheel>& wheels() const { return wheels_; }
  const std::vector<VehicleDofs>& vehicles() const { return vehicles_; }
  double total_mass_kg() const { return total_mass_; }
  double length_m() const { return length_m_; }  // first to last wheel
  // The equivalent moving forces: each wheel's static load at its offset.
  std::vector<Axle> static_axle_loads() const;

 private:
  std::string name_;
  int n_dofs_ = 0;
  Eigen::SparseMatrix<double> M_, K_, C_;
  Eigen::VectorXd gravity_;
  std::vector<Wheel> wheels_;
  std::vector<VehicleDofs> vehicles_;
  double total_mass_ = 0.0;
  double length_m_ = 0.0;
};

constexpr double standard_gravity = 9.81;  // m/s², as in EN 1991-2 load models

}  // namespace viaduct
