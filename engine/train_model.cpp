#include "engine/train_model.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace viaduct {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// k·(a − b)(a − b)ᵀ between two vehicle points (b may be empty: the wheel side, held fixed).
void add_link(Triplets& t, const VehiclePoint& a, const VehiclePoint& b, double k) {
  std::array<int, 4> d{};
  std::array<double, 4> w{};
  int n = 0;
  for (int i = 0; i < 2; ++i)
    if (a.dof[i] >= 0) d[n] = a.dof[i], w[n++] = a.weight[i];
  for (int i = 0; i < 2; ++i)
    if (b.dof[i] >= 0) d[n] = b.dof[i], w[n++] = -b.weight[i];
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) t.emplace_back(d[r], d[c], k * w[r] * w[c]);
}

// Rigid body with DOFs (z, θ) about its centre of mass at s_cm: z(s) = z + (s_cm − s)·θ (nose-up θ > 0).
VehiclePoint body_point(int z, int pitch, double s_cm, double s) {
  VehiclePoint p;
  p.dof = {z, pitch};
  p.weight = {1.0, pitch >= 0 ? s_cm - s : 0.0};
  return p;
}

void require_positive(const VehicleInput& v, double value, const char* what) {
  if (!(value > 0) || !std::isfinite(value)) throw std::invalid_argument("vehicle \"" + v.name + "\": " + what + " must be > 0");
}
void require_non_negative(const VehicleInput& v, double value, const char* what) {
  if (!(value >= 0) || !std::isfinite(value))
    throw std::invalid_argument("vehicle \"" + v.name + "\": " + what + " must be >= 0");
}

}  // namespace

TrainModel TrainModel::build(const TrainInput& train) {
  if (train.vehicles.empty()) throw std::invalid_argument("train \"" + train.name + "\" has no vehicles");
  TrainModel t;
  t.name_ = train.name;
  Triplets tm, tk, tc;
  std::vector<double> gravity;
  int next = 0;
  auto new_dof = [&](double mass, bool translational) {
    tm.emplace_back(next, next, mass);
    gravity.push_back(translational ? -mass * standard_gravity : 0.0);
    return next++;
  };

  double s_prev_end = 0.0;
  int prev_rear_bogie_z = -1;
  double prev_rear_bogie_s = 0.0;
  for (std::size_t k = 0; k < train.vehicles.size(); ++k) {
    const VehicleInput& v = train.vehicles[k];
    VehicleDofs vd;
    vd.name = v.name;
    vd.role = v.role;
    require_positive(v, v.body_mass_kg, "body_mass_kg");
    require_positive(v, v.wheelset_mass_kg, "wheelset_mass_kg");
    require_positive(v, v.primary_stiffness_N_per_m, "primary_stiffness_N_per_m");
    require_non_negative(v, v.primary_damping_Ns_per_m, "primary_damping_Ns_per_m");
    require_non_negative(v, v.front_overhang_m, "front_overhang_m");
    require_non_negative(v, v.rear_overhang_m, "rear_overhang_m");
    require_non_negative(v, v.gap_m, "gap_m");

    auto add_wheel = [&](double s, const VehiclePoint& attach) {
      Wheel w;
      w.vehicle = static_cast<int>(k);
      w.offset_m = s;  // made relative to the leading wheel below
      w.mass_kg = v.wheelset_mass_kg;
      w.primary_stiffness_N_per_m = v.primary_stiffness_N_per_m;
      w.primary_damping_Ns_per_m = v.primary_damping_Ns_per_m;
      w.attachment = attach;
      add_link(tk, attach, VehiclePoint{}, w.primary_stiffness_N_per_m);
      add_link(tc, attach, VehiclePoint{}, w.primary_damping_Ns_per_m);
      t.wheels_.push_back(w);
      vd.mass_kg += w.mass_kg;
    };

    if (v.kind == VehicleInput::Kind::sprung_mass) {
      if (v.front_bogie_shared) throw std::invalid_argument("vehicle \"" + v.name + "\": a sprung mass cannot share a bogie");
      const double s_front = (k == 0 ? 0.0 : s_prev_end + v.gap_m);
      const double s_wheel = s_front + v.front_overhang_m;
      vd.body_z = new_dof(v.body_mass_kg, true);
      vd.mass_kg += v.body_mass_kg;
      add_wheel(s_wheel, body_point(vd.body_z, -1, s_wheel, s_wheel));
      s_prev_end = s_wheel + v.rear_overhang_m;
      prev_rear_bogie_z = -1;
      t.vehicles_.push_back(vd);
      continue;
    }

    require_positive(v, v.body_pitch_inertia_kgm2, "body_pitch_inertia_kgm2");
    require_positive(v, v.bogie_mass_kg, "bogie_mass_kg");
    require_positive(v, v.bogie_pitch_inertia_kgm2, "bogie_pitch_inertia_kgm2");
    require_positive(v, v.secondary_stiffness_N_per_m, "secondary_stiffness_N_per_m");
    require_non_negative(v, v.secondary_damping_Ns_per_m, "secondary_damping_Ns_per_m");
    require_positive(v, v.bogie_centre_distance_m, "bogie_centre_distance_m");
    if (v.axles_per_bogie < 1) throw std::invalid_argument("vehicle \"" + v.name + "\": axles_per_bogie must be >= 1");
    if (v.axles_per_bogie > 1) require_positive(v, v.wheelbase_m, "wheelbase_m");

    double s_front_bogie;
    if (v.front_bogie_shared) {
      if (prev_rear_bogie_z < 0)
        throw std::invalid_argument("vehicle \"" + v.name + "\": front_bogie_shared needs a bogie car in front of it");
      s_front_bogie = prev_rear_bogie_s;
    } else {
      s_front_bogie = (k == 0 ? 0.0 : s_prev_end + v.gap_m) + v.front_overhang_m;
    }
    const double s_rear_bogie = s_front_bogie + v.bogie_centre_distance_m;
    const double cg = v.body_cg_from_front_bogie_m >= 0 ? v.body_cg_from_front_bogie_m : v.bogie_centre_distance_m / 2;
    const double s_cm = s_front_bogie + cg;
    vd.body_z = new_dof(v.body_mass_kg, true);
    vd.body_pitch = new_dof(v.body_pitch_inertia_kgm2, false);
    vd.mass_kg += v.body_mass_kg;

    auto add_bogie = [&](double s_bogie) {
      const int z = new_dof(v.bogie_mass_kg, true);
      const int th = new_dof(v.bogie_pitch_inertia_kgm2, false);
      vd.bogie_z.push_back(z);
      vd.bogie_pitch.push_back(th);
      vd.mass_kg += v.bogie_mass_kg;
      for (int a = 0; a < v.axles_per_bogie; ++a) {
        const double s_axle =
            v.axles_per_bogie == 1 ? s_bogie : s_bogie - v.wheelbase_m / 2 + a * v.wheelbase_m / (v.axles_per_bogie - 1);
        add_wheel(s_axle, body_point(z, th, s_bogie, s_axle));
      }
      return z;
    };

    // Secondary suspension: body point above each bogie centre ↔ bogie.
    auto add_secondary = [&](double s_bogie, int bogie_z) {
      VehiclePoint bogie;
      bogie.dof = {bogie_z, -1};
      bogie.weight = {1.0, 0.0};
      const VehiclePoint body = body_point(vd.body_z, vd.body_pitch, s_cm, s_bogie);
      add_link(tk, body, bogie, v.secondary_stiffness_N_per_m);
      add_link(tc, body, bogie, v.secondary_damping_Ns_per_m);
    };

    if (v.front_bogie_shared) {
      add_secondary(s_front_bogie, prev_rear_bogie_z);
    } else {
      add_secondary(s_front_bogie, add_bogie(s_front_bogie));
    }
    const int zr = add_bogie(s_rear_bogie);
    add_secondary(s_rear_bogie, zr);
    prev_rear_bogie_z = zr;
    prev_rear_bogie_s = s_rear_bogie;
    s_prev_end = s_rear_bogie + v.rear_overhang_m;
    t.vehicles_.push_back(vd);
  }

  t.n_dofs_ = next;
  auto to_sparse = [&](const Triplets& tr) {
    Eigen::SparseMatrix<double> m(next, next);
    m.setFromTriplets(tr.begin(), tr.end());
    m.makeCompressed();
    return m;
  };
  t.M_ = to_sparse(tm);
  t.K_ = to_sparse(tk);
  t.C_ = to_sparse(tc);
  t.gravity_ = Eigen::Map<Eigen::VectorXd>(gravity.data(), next);

  // Offsets behind the leading wheel, in running order.
  std::stable_sort(t.wheels_.begin(), t.wheels_.end(), [](const Wheel& a, const Wheel& b) { return a.offset_m < b.offset_m; });
  const double s0 = t.wheels_.front().offset_m;
  for (Wheel& w : t.wheels_) w.offset_m -= s0;
  t.length_m_ = t.wheels_.back().offset_m;
  for (const auto& vd : t.vehicles_) t.total_mass_ += vd.mass_kg;

  // Static wheel loads on a rigid smooth track: K_V q = g_V, then Pⱼ = mⱼ g − kⱼ·z_attachment.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(t.K_);
  if (ldlt.info() != Eigen::Success) throw std::invalid_argument("train \"" + train.name + "\": suspension is not stable");
  const Eigen::VectorXd q = ldlt.solve(t.gravity_);
  for (Wheel& w : t.wheels_) {
    double z = 0.0;
    for (int i = 0; i < 2; ++i)
      if (w.attachment.dof[i] >= 0) z += w.attachment.weight[i] * q[w.attachment.dof[i]];
    w.static_load_N = w.mass_kg * standard_gravity - w.primary_stiffness_N_per_m * z;
  }
  return t;
}

std::vector<Axle> TrainModel::static_axle_loads() const {
  std::vector<Axle> a;
  for (const Wheel& w : wheels_) a.push_back({w.offset_m, w.static_load_N});
  return a;
}

}  // namespace viaduct
