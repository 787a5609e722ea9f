#include "engine/coupled_passage.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "engine/coupled_solver.hpp"
#include "engine/divergence.hpp"
#include "engine/energy_balance.hpp"
#include "input/json_input.hpp"  // format_number
#include "engine/modes.hpp"
#include "engine/newmark.hpp"
#include "engine/passage_block.hpp"
#include "engine/section_recorder.hpp"
#include "engine/sparse_ldlt.hpp"

namespace viaduct {
namespace {

using detail::CoupledSolver;  // engine/coupled_solver.hpp
using detail::dot4;
using detail::point_value;
using detail::WheelPlace;

// Right-hand side of the static problem (v = 0): gravity and the irregularity under each wheel.
void static_rhs(const TrainModel& t, const std::vector<WheelPlace>& places, Eigen::VectorXd& b_s, Eigen::VectorXd& b_v) {
  b_v = t.gravity_force();
  for (std::size_t j = 0; j < places.size(); ++j) {
    const Wheel& w = t.wheels()[j];
    const WheelPlace& p = places[j];
    for (int i = 0; i < 2; ++i)
      if (w.attachment.dof[i] >= 0) b_v[w.attachment.dof[i]] += w.attachment.weight[i] * w.primary_stiffness_N_per_m * p.r.z;
    if (!p.on_beam) continue;
    const double f = -(w.mass_kg * standard_gravity + w.primary_stiffness_N_per_m * p.r.z);
    for (int i = 0; i < 4; ++i)
      if (p.dof[i] >= 0) b_s[p.dof[i]] += p.N[i] * f;
  }
}

// A wheel's vertical motion by the chain rule (z = N·q + r): ż = N·q̇ + v N'·q + v r',
// z̈ = N·q̈ + 2v N'·q̇ + v² N''·q + v² r''.
struct WheelMotion {
  double z = 0.0, dz = 0.0, ddz = 0.0;
};
template <class Displacements, class Velocities, class Accelerations>  // Eigen vectors or a NewmarkStateView's readers
WheelMotion chain_rule_motion(const WheelPlace& p, double v, const Displacements& us, const Velocities& vs,
                              const Accelerations& as) {
  WheelMotion m{p.r.z, v * p.r.dz, v * v * p.r.ddz};
  if (p.on_beam) {
    m.z += dot4(p.N, p.dof, us);
    m.dz += dot4(p.N, p.dof, vs) + v * dot4(p.dN, p.dof, us);
    m.ddz += dot4(p.N, p.dof, as) + 2 * v * dot4(p.dN, p.dof, vs) + v * v * dot4(p.ddN, p.dof, us);
  }
  return m;
}

// P_j = m (z̈_j + g) − [k (z_b − z_j) + c (ż_b − ż_j)]  (upwards on the wheel).
double contact_force(const Wheel& w, const WheelMotion& m, const Eigen::VectorXd& uv, const Eigen::VectorXd& vv) {
  const double f = w.primary_stiffness_N_per_m * (point_value(w.attachment, uv) - m.z) +
                   w.primary_damping_Ns_per_m * (point_value(w.attachment, vv) - m.dz);
  return w.mass_kg * (m.ddz + standard_gravity) - f;
}

}  // namespace

CoupledStatics coupled_static_equilibrium(const StructureModel& structure, const TrainModel& train, double x_lead,
                                          const IrregularityProfile& irregularity) {
  CoupledSolver solver(structure, train);
  solver.set_coefficients(0.0, 0.0);
  solver.place_wheels(x_lead, irregularity);
  Eigen::VectorXd b_s = Eigen::VectorXd::Zero(structure.n_dofs()), b_v;
  static_rhs(train, solver.places(), b_s, b_v);
  CoupledStatics out;
  solver.solve(0.0, b_s, b_v, out.structure, out.vehicles);
  const Eigen::VectorXd zs = Eigen::VectorXd::Zero(structure.n_dofs()), zv = Eigen::VectorXd::Zero(train.n_dofs());
  for (std::size_t j = 0; j < train.wheels().size(); ++j)
    out.contact_force_N.push_back(
        contact_force(train.wheels()[j], chain_rule_motion(solver.places()[j], 0.0, out.structure, zs, zs), out.vehicles, zv));
  return out;
}

namespace {

// Row-major copies of the matrices every case multiplies each step or each energy check (issue 41: the
// train's M and C products were 5 % of the seed model's k = 16 step, Eigen's column-major product
// scattering into the result). A row's entries are taken in ascending column order, which is the order in
// which the column-major product adds them into that row: the same bits.
using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
struct RowProducts {
  RowMatrix train_mass, train_damping, train_stiffness, structure_mass, structure_stiffness;
  RowProducts(const StructureModel& s, const TrainModel& t)
      : train_mass(t.mass()),
        train_damping(t.damping()),
        train_stiffness(t.stiffness()),
        structure_mass(s.mass()),
        structure_stiffness(s.stiffness()) {
    for (RowMatrix* m : {&train_mass, &train_damping, &train_stiffness, &structure_mass, &structure_stiffness})
      m->makeCompressed();
  }
};

// s + Σ_j A_ij x_j over row i's stored entries, in ascending j (RowProducts).
inline double add_row(const RowMatrix& A, int i, const double* x, double s) {
  const int* col = A.innerIndexPtr();
  const double* val = A.valuePtr();
  for (int q = A.outerIndexPtr()[i]; q < A.outerIndexPtr()[i + 1]; ++q) s += val[q] * x[col[q]];
  return s;
}
// y = A x (Eigen's y.noalias() = A * x, bit for bit).
inline void row_product(const RowMatrix& A, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  y.resize(A.rows());
  for (int i = 0; i < A.rows(); ++i) y[i] = add_row(A, i, x.data(), 0.0);
}

// What the cases of one block share: the models, the speed, the step and the start (issue 20).
struct PassageFrame {
  const StructureModel& structure;
  const TrainModel& train;
  const NewmarkRecurrence& recurrence;
  double v, dt, x_start, measured_from, measured_to;
  int steps;
  const RowProducts& products;
};

// One interaction passage's own state and outputs, stepped by run_interaction_passages: the loads and
// right-hand sides before each step (prepare), the vehicles, outputs and guards after it (finish_step).
class InteractionCase {
 public:
  InteractionCase(const PassageFrame& f, const InteractionInput& in, bool keep_history)
      : f_(f),
        in_(in),
        keep_history_(keep_history),
        recorder_(f.structure, in.outputs),
        wheels_(f.train.wheels()),
        nw_(static_cast<int>(f.train.wheels().size())) {
    for (int k : in.outputs.vehicle_histories)
      if (k < 0 || k >= static_cast<int>(f.train.vehicles().size()))
        throw std::invalid_argument("outputs.vehicles: vehicle " + std::to_string(k) + " does not exist (train has " +
                                    std::to_string(f.train.vehicles().size()) + ")");
    for (int j : in.outputs.wheel_histories)
      if (j < 0 || j >= nw_)
        throw std::invalid_argument("outputs.wheels: wheel " + std::to_string(j) + " does not exist (train has " +
                                    std::to_string(nw_) + ")");
    const int ns = f.structure.n_dofs(), nv = f.train.n_dofs();
    contact_.assign(nw_, 0.0);
    motion_.resize(nw_);
    before_.resize(nw_);
    tmp_s_.resize(ns);
    vs_ = Eigen::VectorXd::Zero(ns);
    for (Eigen::VectorXd* x : {&dv_, &tmp_v_, &w1v_, &w2v_, &uv_new_}) x->resize(nv);
  }

  // The static equilibrium of the coupled system (train on the approach) as the state at rest, with the
  // solver's coefficients (0, 0); then the outputs' set-up and the first record.
  // The block's interleaved vectors (n × k): this case is column c; F is zeroed by the driver each step.
  void start(CoupledSolver& solver, PassageResult& res, double* U, double* W1, double* W2, double* F, int k, int c) {
    const int ns = f_.structure.n_dofs(), nv = f_.train.n_dofs();
    res_ = &res;
    solver.place_wheels(f_.x_start, in_.irregularity);
    places_ = solver.places();
    Eigen::VectorXd bs = Eigen::VectorXd::Zero(ns);
    static_rhs(f_.train, places_, bs, bv_);
    solver.solve(0.0, bs, bv_, us_, uv_);
    if (in_.initial_structure_velocity.size() == ns) vs_ = in_.initial_structure_velocity;
    else if (in_.initial_structure_velocity.size() != 0)
      throw std::invalid_argument("initial_structure_velocity: expected one value per structure DOF");
    // The structure's state is (u, w₁, w₂) (engine/newmark_recurrence.hpp), advanced inside the solve
    // (NewmarkSystem::backward_update); u̇ and ü are read from it where needed. At rest: ü = 0.
    const NewmarkRecurrence& rc = f_.recurrence;
    const Eigen::VectorXd w1 = rc.m0 * us_ + rc.m2 * vs_, w2 = rc.c1 * us_ + rc.c4 * vs_;
    for (int i = 0; i < ns; ++i) {
      const std::size_t at = static_cast<std::size_t>(i) * k + c;
      U[at] = us_[i];
      W1[at] = w1[i];
      W2[at] = w2[i];
    }
    state_ = NewmarkStateView{U + c, W1 + c, W2 + c, &f_.recurrence, k};
    F_ = F + c;
    k_ = k;
    vv_ = Eigen::VectorXd::Zero(nv);
    av_ = Eigen::VectorXd::Zero(nv);
    res.vehicles.resize(f_.train.vehicles().size());
    for (std::size_t k = 0; k < res.vehicles.size(); ++k) {
      res.vehicles[k].name = f_.train.vehicles()[k].name;
      res.vehicles[k].min_contact_force_N = std::numeric_limits<double>::infinity();
      res.vehicles[k].max_contact_force_N = -std::numeric_limits<double>::infinity();
    }
    res.wheels.assign(wheels_.size(),
                      WheelExtremes{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
    every_ = std::max(1, in_.outputs.history_every);
    if (keep_history_) {
      auto& cols = res.history.columns;
      cols.push_back("t_s");
      recorder_.add_columns(cols);
      for (int k : in_.outputs.vehicle_histories) {
        cols.push_back("body_a_ms2@vehicle=" + std::to_string(k));
        if (!f_.train.vehicles()[k].bogie_z.empty()) cols.push_back("bogie_a_ms2@vehicle=" + std::to_string(k));
      }
      for (int j : in_.outputs.wheel_histories) cols.push_back("contact_N@wheel=" + std::to_string(j));
    }
    record(0, 0.0);
    // The energy balance (engine/energy_balance.hpp), kept step by step and checked every few steps: a
    // passage whose moving contact creates energy has left the physics and ends as diverged.
    double weight = 0.0, kinetic = 0.0, strain = 0.0;
    for (const Wheel& w : wheels_) weight += std::abs(w.static_load_N);
    energies(kinetic, strain);
    energy_.emplace(nw_, f_.dt, weight, kinetic, strain);
  }

  // Before step `step` (t = step dt), the solver's wheels already placed at t: this case's rail under
  // them, and its right-hand sides.
  void prepare(const CoupledSolver& solver, int step) {
    const double v = f_.v, t = step * f_.dt;
    const double m0 = f_.recurrence.m0, m2 = f_.recurrence.m2, m3 = f_.recurrence.m3, am = f_.recurrence.alpha_m;
    const double c1 = f_.recurrence.c1, c4 = f_.recurrence.c4, c5 = f_.recurrence.c5;
    const auto u = state_.displacement(), w1s = state_.w1_state(), w2s = state_.w2_state();
    // A wheel off the beam keeps only on_beam = false and its rail: its shape functions and DOFs are read
    // nowhere (every reader asks on_beam first), so they are not copied (issue 41: most of ICE 2's 56 wheels
    // are off the seed model's 96 m of rail at any time).
    for (int j = 0; j < nw_; ++j) {
      const WheelPlace& p = places_[j];
      WheelBefore& b = before_[j];
      b.on_beam = p.on_beam;
      if (p.on_beam) b.N = p.N, b.dof = p.dof;
      b.rail_then = p.on_beam ? dot4(p.N, p.dof, u) : 0.0;
      b.rail_new_place = 0.0;
      b.contact = contact_[j];
      b.motion = motion_[j];
    }
    // The places are the solver's (the same for every case of the block); the rail is this case's.
    const std::vector<WheelPlace>& now = solver.places();
    const double x_lead = f_.x_start + v * t;
    for (int j = 0; j < nw_; ++j) {
      WheelPlace& p = places_[j];
      if (now[j].on_beam) p = now[j];
      else p.on_beam = false;
      p.r = in_.irregularity.at(x_lead - wheels_[j].offset_m);
      if (p.on_beam) before_[j].rail_new_place = dot4(p.N, p.dof, u);
    }
    // Newmark: (K + m0 M + c1 C)_{n+1} u_{n+1} = F_{n+1} + M_{n+1} (m0 u + m2 u̇ + m3 ü) + C_{n+1} (c1 u + c4 u̇ + c5 ü).
    w1v_ = m0 * uv_ + m2 * vv_ + m3 * av_;
    w2v_ = c1 * uv_ + c4 * vv_ + c5 * av_;
    // The wheels' terms into this case's column of F (zeroed by the driver); M w₁ + C w₂ are added
    // inside the solve.
    // bv = g + M_V w₁ + C_V w₂, each row's products in Eigen's order (RowProducts).
    const Eigen::VectorXd& gravity = f_.train.gravity_force();
    bv_.resize(gravity.size());
    for (int i = 0; i < gravity.size(); ++i)
      bv_[i] = add_row(f_.products.train_damping, i, w2v_.data(), add_row(f_.products.train_mass, i, w1v_.data(), gravity[i]));
    for (int j = 0; j < nw_; ++j) {
      const Wheel& w = wheels_[j];
      const WheelPlace& p = places_[j];
      const double m = w.mass_kg, k = w.primary_stiffness_N_per_m, c = w.primary_damping_Ns_per_m;
      // Vehicle side: the irregularity lifts the wheel end of the primary suspension; C_VS = −c T Nᵀ.
      double lift = k * p.r.z + c * v * p.r.dz;
      if (p.on_beam) lift -= c * dot4(p.N, p.dof, w2s);
      for (int i = 0; i < 2; ++i)
        if (w.attachment.dof[i] >= 0) bv_[w.attachment.dof[i]] += w.attachment.weight[i] * lift;
      if (!p.on_beam) continue;
      // Structure side: wheel mass and damping terms of M_{n+1}, C_{n+1}, and the external forces
      // −N [m (g + v² r'') + k r + c v r'].
      double fw = m * dot4(p.N, p.dof, w1s) + 2 * v * m * dot4(p.dN, p.dof, w2s) + c * dot4(p.N, p.dof, w2s) -
                  c * point_value(w.attachment, w2v_) - (m * (standard_gravity + v * v * p.r.ddz) + k * p.r.z + c * v * p.r.dz);
      if (am != 0.0) {
        // Bossak: the wheel's inertia m [(1 − α_m) z̈_{n+1} + α_m z̈_n]. The state's w₁ holds (1 − α_m) w₁ −
        // α_m ü_n of plain Newmark, so N·ü_n returns; the Coriolis and r'' terms scale by 1 − α_m, and the
        // wheel's own acceleration at t_n (its chain-rule z̈_n) enters with α_m.
        fw += am * (m * dot4(p.N, p.dof, state_.acceleration()) - 2 * v * m * dot4(p.dN, p.dof, w2s) + m * v * v * p.r.ddz -
                    m * before_[j].motion.ddz);
      }
      for (int i = 0; i < 4; ++i)
        if (p.dof[i] >= 0) F_[static_cast<std::size_t>(p.dof[i]) * k_] += p.N[i] * fw;
    }
  }

  // The vehicles' vectors of this case in the block solve.
  const Eigen::VectorXd* vehicle_rhs() const { return &bv_; }
  Eigen::VectorXd* vehicle_solution() { return &uv_new_; }
  // After the solve of step `step`: the divergence guard, the vehicles' Newmark update, the outputs, the
  // energy increments and (every balance_every steps) the energy bound.
  void finish_step(int step, double max_abs_us) {
    const double t = step * f_.dt;
    const NewmarkRecurrence& rc = f_.recurrence;
    if (!(max_abs_us <= divergence_displacement_m) || !uv_new_.allFinite())  // the first also catches NaN
      throw DivergenceError("interaction passage diverged (non-finite or unbounded state) at t = " + std::to_string(t) + " s", t);
    // The vehicles, kept as (u, u̇, ü) (their few DOFs are read whole): the recurrence's textbook form.
    for (Eigen::Index i = 0; i < uv_.size(); ++i) rc.advance(uv_new_[i], uv_[i], vv_[i], av_[i]);
    dv_ = uv_new_ - uv_;
    uv_ = uv_new_;
    record(step, t);
    // The step's energy increments (engine/energy_balance.hpp): gravity on the bodies, and per wheel
    // its motion, contact force and rail increments N_n·Δq, N_{n+1}·Δq at both ends of the step.
    energy_->add_gravity_work(f_.train.gravity_force().dot(dv_));
    for (int j = 0; j < nw_; ++j) {
      const Wheel& w = wheels_[j];
      const WheelPlace& p = places_[j];
      const WheelBefore& b = before_[j];
      WheelStep ws;
      ws.mass_kg = w.mass_kg;
      ws.damping_Ns_per_m = w.primary_damping_Ns_per_m;
      ws.z0 = b.motion.z, ws.dz0 = b.motion.dz, ws.ddz0 = b.motion.ddz;
      ws.z1 = motion_[j].z, ws.dz1 = motion_[j].dz, ws.ddz1 = motion_[j].ddz;
      ws.contact0_N = b.contact;
      ws.contact1_N = contact_[j];
      ws.rail_increment0_m = b.on_beam ? dot4(b.N, b.dof, state_.displacement()) - b.rail_then : 0.0;
      ws.rail_increment1_m = p.on_beam ? dot4(p.N, p.dof, state_.displacement()) - b.rail_new_place : 0.0;
      ws.bogie_increment_m = point_value(w.attachment, dv_);
      ws.measured = b.on_beam && p.on_beam && measured(wheel_x(j, t - f_.dt)) && measured(wheel_x(j, t));
      energy_->add_wheel_step(j, ws);
    }
    if (step % balance_every == 0 || step == f_.steps) check_energy(t);
    if (in_.observer) {  // whole velocity vectors only for an observer
      copy_state();
      in_.observer(t, us_, vs_, uv_, vv_);
    }
  }

  void finish() {
    PassageResult& res = *res_;
    for (auto& e : res.vehicles)
      if (!std::isfinite(e.min_contact_force_N)) e.min_contact_force_N = e.max_contact_force_N = 0.0;
    for (auto& e : res.wheels)
      if (!std::isfinite(e.min_contact_force_N)) e.min_contact_force_N = e.max_contact_force_N = 0.0;
    res.energy = energy_->balance();
    recorder_.write_extremes(res);
  }

 private:
  static constexpr int balance_every = 64;  // steps between checks of the bound (each costs four matrix products)
  // A wheel's state at t_n for the step's increments: its element and shape functions, N_n·q_n, and
  // N_{n+1}·q_n once the wheels are placed at t_{n+1}.
  struct WheelBefore {
    std::array<double, 4> N{};
    std::array<int, 4> dof{-1, -1, -1, -1};
    bool on_beam = false;
    double rail_then = 0.0, rail_new_place = 0.0, contact = 0.0;
    WheelMotion motion;
  };

  // Wheel j's position at t, and whether it is in the measured zone (on the rail, outside its end
  // transitions, which are numerical buffers): contact extremes and the energy bound are taken there.
  double wheel_x(int j, double t) const { return f_.x_start + f_.v * t - wheels_[j].offset_m; }
  bool measured(double x) const { return x >= f_.measured_from && x <= f_.measured_to; }

  void record(int step, double t) {
    PassageResult& res = *res_;
    const TrainModel& train = f_.train;
    std::vector<double>* row = (keep_history_ && step % every_ == 0) ? &res.history.values : nullptr;
    if (row) row->push_back(t);
    for (int j = 0; j < nw_; ++j) {
      motion_[j] = chain_rule_motion(places_[j], f_.v, state_.displacement(), state_.velocity(), state_.acceleration());
      contact_[j] = contact_force(wheels_[j], motion_[j], uv_, vv_);
    }
    if (recorder_.reads_deck_loads()) {  // a bare deck: the wheels' contact forces stand on it (issue 39 item 3)
      std::vector<LocatedLoad>& loads = recorder_.deck_loads();
      loads.clear();
      for (int j = 0; j < nw_; ++j) {
        if (!places_[j].on_beam) continue;
        const LocatedLoad l = locate_load(f_.structure.bridge_beam(), wheel_x(j, t), contact_[j]);
        if (l.element >= 0) loads.push_back(l);
      }
    }
    recorder_.record(state_, row);
    for (std::size_t k = 0; k < train.vehicles().size(); ++k) {
      const VehicleDofs& vd = train.vehicles()[k];
      VehicleExtremes& e = res.vehicles[k];
      e.max_abs_body_acceleration_ms2 = std::max(e.max_abs_body_acceleration_ms2, std::abs(av_[vd.body_z]));
      for (int z : vd.bogie_z) e.max_abs_bogie_acceleration_ms2 = std::max(e.max_abs_bogie_acceleration_ms2, std::abs(av_[z]));
    }
    for (int j = 0; j < nw_; ++j) {
      const WheelPlace& p = places_[j];
      if (!p.on_beam || !measured(wheel_x(j, t))) continue;
      WheelExtremes& we = res.wheels[j];
      we.min_contact_force_N = std::min(we.min_contact_force_N, contact_[j]);
      we.max_contact_force_N = std::max(we.max_contact_force_N, contact_[j]);
      VehicleExtremes& e = res.vehicles[wheels_[j].vehicle];
      e.min_contact_force_N = std::min(e.min_contact_force_N, contact_[j]);
      e.max_contact_force_N = std::max(e.max_contact_force_N, contact_[j]);
      e.max_unloading_ratio =
          std::max(e.max_unloading_ratio, (wheels_[j].static_load_N - contact_[j]) / wheels_[j].static_load_N);
      if (contact_[j] < 0 && !res.contact_loss.occurred) res.contact_loss = {true, t, j, contact_[j]};
    }
    if (row) {
      for (int k : in_.outputs.vehicle_histories) {
        const VehicleDofs& vd = train.vehicles()[k];
        row->push_back(av_[vd.body_z]);
        if (!vd.bogie_z.empty()) row->push_back(av_[vd.bogie_z.front()]);
      }
      for (int j : in_.outputs.wheel_histories) row->push_back(contact_[j]);
    }
  }

  // Kinetic and strain energy of the present state: structure, vehicles, wheels, primary springs
  // (K_V holds ½ k z_b² of each; the rest of ½ k (z_b − z_w)² is added per wheel).
  void energies(double& kinetic, double& strain) {
    copy_state();
    row_product(f_.products.structure_mass, vs_, tmp_s_);
    kinetic = 0.5 * vs_.dot(tmp_s_);
    row_product(f_.products.structure_stiffness, us_, tmp_s_);
    strain = 0.5 * us_.dot(tmp_s_);
    row_product(f_.products.train_mass, vv_, tmp_v_);
    kinetic += 0.5 * vv_.dot(tmp_v_);
    row_product(f_.products.train_stiffness, uv_, tmp_v_);
    strain += 0.5 * uv_.dot(tmp_v_);
    for (int j = 0; j < nw_; ++j) {
      const Wheel& w = wheels_[j];
      kinetic += 0.5 * w.mass_kg * motion_[j].dz * motion_[j].dz;
      strain += w.primary_stiffness_N_per_m * motion_[j].z * (0.5 * motion_[j].z - point_value(w.attachment, uv_));
    }
  }
  // The structure's displacement and velocity as whole vectors (us_, vs_), for products with K and M.
  void copy_state() {
    const auto u = state_.displacement();
    const auto v = state_.velocity();
    for (int i = 0; i < us_.size(); ++i) {
      us_[i] = u[i];
      vs_[i] = v[i];
    }
  }
  void check_energy(double t) {
    double kinetic = 0.0, strain = 0.0;
    energies(kinetic, strain);
    EnergyAccount& energy = *energy_;
    if (!energy.checkpoint(t, kinetic, strain)) return;
    const int j = energy.worst_wheel();
    throw DivergenceError(
        "interaction passage diverged at t = " + format_number(t) + " s: the moving contact created " +
            format_number(energy.created_J()) + " J, " + format_number(100 * energy.created_J() / energy.balance().scale_J) +
            " % of the energy exchanged (limit " + format_number(100 * energy_creation_limit) + " %), most of it at wheel " +
            std::to_string(j) + " (" + format_number(j >= 0 ? energy.created_by_J(j) : 0.0) + " J; contact force now " +
            format_number(j >= 0 ? contact_[j] : 0.0) + " N)",
        t);
  }

  const PassageFrame& f_;
  const InteractionInput& in_;
  bool keep_history_;
  SectionRecorder recorder_;
  const std::vector<Wheel>& wheels_;
  int nw_;
  PassageResult* res_ = nullptr;
  int every_ = 1;
  std::vector<WheelPlace> places_;
  Eigen::VectorXd us_, uv_, vs_, vv_, av_, bv_;  // us_, vs_: copies of the state column (copy_state)
  double* F_ = nullptr;                          // this case's column of the block's structure loads
  int k_ = 1;
  Eigen::VectorXd tmp_s_, dv_, tmp_v_, w1v_, w2v_, uv_new_;
  NewmarkStateView state_{nullptr, nullptr, nullptr, nullptr};
  std::vector<double> contact_;
  std::vector<WheelMotion> motion_;
  std::vector<WheelBefore> before_;
  std::optional<EnergyAccount> energy_;
};

// The cases of one block must differ only in what each column carries (issue 20).
void check_block(const std::vector<InteractionInput>& in) {
  auto same_solver = [](const SolverSettings& a, const SolverSettings& b) {
    return a.dt_s == b.dt_s && a.newmark_beta == b.newmark_beta && a.newmark_gamma == b.newmark_gamma &&
           a.alpha_m() == b.alpha_m() && a.alpha_f() == b.alpha_f() && a.free_vibration_s == b.free_vibration_s;
  };
  auto same_or_nan = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (const InteractionInput& x : in)
    if (x.speed_m_per_s != in[0].speed_m_per_s || !same_solver(x.solver, in[0].solver) ||
        !same_or_nan(x.start_x_m, in[0].start_x_m) || !same_or_nan(x.duration_s, in[0].duration_s) ||
        x.reference_rebuild_every_step != in[0].reference_rebuild_every_step)
      throw std::invalid_argument("interaction block: its cases must share speed, solver, start and duration");
  if (in[0].reference_rebuild_every_step && in.size() > 1)
    throw std::invalid_argument("interaction block: the reference solver runs one case at a time");
}

// The result's fields every case of a block shares: the analysis, the scheme, the duration and steps.
PassageResult interaction_base(const StructureModel& structure, const TrainModel& train, const InteractionInput& in,
                               double x_start) {
  const SolverSettings& st = in.solver;
  PassageResult base;
  base.analysis = "interaction";
  base.dofs = structure.n_dofs() + train.n_dofs();
  base.dt_s = st.dt_s;
  base.solver = st;
  base.speed_m_per_s = in.speed_m_per_s;
  base.rayleigh = structure.rayleigh();
  base.duration_s = std::isnan(in.duration_s)
                        ? (structure.running_beam().x_end() - x_start + train.length_m()) / in.speed_m_per_s + st.free_vibration_s
                        : in.duration_s;
  base.steps = detail::passage_steps(base.duration_s, st.dt_s);
  return base;
}

// One block's run (issue 20): its cases, their interleaved columns and the solver they share. A case
// that fails leaves the block; the others go on unchanged.
class InteractionBlock {
 public:
  InteractionBlock(const PassageFrame& frame, const std::vector<InteractionInput>& inputs, bool keep_history,
                   std::vector<InteractionOutcome>& out)
      : f_(frame),
        out_(out),
        k_(static_cast<int>(inputs.size())),
        solver_(frame.structure, frame.train, inputs[0].reference_rebuild_every_step),
        cols_(frame.structure.n_dofs(), k_),
        active_(static_cast<std::size_t>(k_), 0),
        b_v_(static_cast<std::size_t>(k_)),
        x_v_(static_cast<std::size_t>(k_)),
        max_abs_u_(static_cast<std::size_t>(k_), 0.0) {
    for (int c = 0; c < k_; ++c) cases_.push_back(std::make_unique<InteractionCase>(frame, inputs[c], keep_history));
  }

  // Each case at rest in its own static equilibrium (its rail under the wheels), solved with the
  // solver's static coefficients; then the step matrix factorised once for the block.
  void start() {
    solver_.set_coefficients(0.0, 0.0);
    for (int c = 0; c < k_; ++c) {
      try {
        cases_[c]->start(solver_, out_[c].result, cols_.U.data(), cols_.W1.data(), cols_.W2.data(), cols_.F.data(), k_, c);
        active_[c] = 1;
      } catch (const std::invalid_argument&) {
        throw;  // an input error is the block's (the same for all its cases)
      } catch (...) {
        leave(c);
      }
    }
    const NewmarkRecurrence& rc = f_.recurrence;
    solver_.set_coefficients(rc.m0, rc.c1, 1 - rc.alpha_m);
  }

  // The time loop: the wheels placed once per step, each case's right-hand side, one solve of the k
  // columns, each case's update.
  void run() {
    const CoupledSolver::Block blk = block();
    const IrregularityProfile smooth;
    for (int step = 1; step <= f_.steps && any_active(); ++step) {
      clear_wheel_loads();
      solver_.place_wheels(f_.x_start + f_.v * (step * f_.dt), smooth);
      for (int c = 0; c < k_; ++c) try {
          if (active_[c]) cases_[c]->prepare(solver_, step);
        } catch (...) {
          leave(c);
        }
      try {
        solver_.step_block(f_.v, f_.recurrence, blk);
      } catch (...) {
        for (int c = 0; c < k_; ++c)
          if (active_[c]) leave(c);
      }
      for (int c = 0; c < k_; ++c) try {
          if (active_[c]) cases_[c]->finish_step(step, max_abs_u_[c]);
        } catch (...) {
          leave(c);
        }
    }
  }

  void finish(double wall_s) {
    for (int c = 0; c < k_; ++c) {
      if (!out_[c].error) cases_[c]->finish();
      out_[c].result.wall_time_s = wall_s / k_;  // the block's time, shared
    }
  }

 private:
  void leave(int c) {
    out_[c].error = std::current_exception();
    active_[c] = 0;
    cols_.zero_column(c);
  }
  // F back to zero before the next step's loads: only the entries under the last step's wheels were written
  // (the cases' terms and the vehicles' condensation), so only they are cleared (issue 41: the whole n × k
  // F cleared each step was 2 % of the seed model's k = 16 step).
  void clear_wheel_loads() {
    for (const WheelPlace& p : solver_.places()) {
      if (!p.on_beam) continue;
      for (int d : p.dof)
        if (d >= 0) std::fill_n(cols_.F.data() + static_cast<std::size_t>(d) * k_, k_, 0.0);
    }
  }
  bool any_active() const { return std::find(active_.begin(), active_.end(), char(1)) != active_.end(); }
  CoupledSolver::Block block() {
    for (int c = 0; c < k_; ++c) {
      b_v_[c] = cases_[c]->vehicle_rhs();
      x_v_[c] = cases_[c]->vehicle_solution();
    }
    CoupledSolver::Block blk;
    blk.k = k_;
    blk.F = cols_.F.data();
    blk.U = cols_.U.data();
    blk.W1 = cols_.W1.data();
    blk.W2 = cols_.W2.data();
    blk.b_v = b_v_.data();
    blk.x_v = x_v_.data();
    blk.active = active_.data();
    blk.max_abs_u = max_abs_u_.data();
    return blk;
  }

  const PassageFrame& f_;
  std::vector<InteractionOutcome>& out_;
  int k_;
  CoupledSolver solver_;
  std::vector<std::unique_ptr<InteractionCase>> cases_;
  detail::BlockColumns cols_;
  std::vector<char> active_;  // not std::vector<bool>: the Block reads its data()
  std::vector<const Eigen::VectorXd*> b_v_;
  std::vector<Eigen::VectorXd*> x_v_;
  std::vector<double> max_abs_u_;
};

}  // namespace

std::vector<InteractionOutcome> run_interaction_passages(const StructureModel& structure, const TrainModel& train,
                                                         const std::vector<InteractionInput>& inputs, bool keep_history) {
  if (inputs.size() > static_cast<std::size_t>(LdltFactor::max_block))
    return detail::in_blocks<InteractionOutcome>(inputs, [&](const std::vector<InteractionInput>& part) {
      return run_interaction_passages(structure, train, part, keep_history);
    });
  // A bare viaduct (issue 39): the wheels would run on the decks themselves, over the joint gaps' break in
  // the running surface, which no contact model here describes; with a track they run on the rail.
  if (!structure.has_track() && structure.n_decks() > 1)
    throw std::invalid_argument("interaction on a viaduct of " + std::to_string(structure.n_decks()) +
                                " decks needs a track: without one the wheels would run over the joint gaps on the decks "
                                "(moving forces run on a bare viaduct; give \"track\" for interaction)");
  // A bare deck with torsion (issue 40): the wheels' contact reads the deck's w alone (four Hermite terms),
  // not w + e·φ; under a track they run on the rail, whose layers stand on the deck at e.
  if (!structure.has_track() && structure.bridge_beam().has_twist())
    throw std::invalid_argument(
        "interaction on a deck with torsion (bridge.GJ_Nm2) needs a track: the wheels would read "
        "the deck's axis, not the loaded track's line (moving forces run on a bare deck with "
        "torsion; give \"track\" for interaction)");
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<InteractionOutcome> out(inputs.size());
  if (inputs.empty()) return out;
  check_block(inputs);
  const InteractionInput& in = inputs[0];
  if (!(in.speed_m_per_s > 0)) throw std::invalid_argument("speed must be > 0");
  const BeamMesh& beam = structure.running_beam();
  const double x_start = std::isnan(in.start_x_m) ? beam.x_begin() : in.start_x_m;
  const PassageResult base = interaction_base(structure, train, in, x_start);
  const NewmarkRecurrence recurrence = in.solver.scheme();
  if (recurrence.alpha_f != 0.0)  // the contact is written at t_{n+1} (check_interaction_scheme refuses it at input)
    throw std::invalid_argument(std::string("interaction: the scheme \"") + scheme_name(in.solver.family) +
                                "\" balances the stiffness at the alpha_f point, which the wheel-rail contact is not");
  const RowProducts products(structure, train);
  const PassageFrame frame{structure,
                           train,
                           recurrence,
                           in.speed_m_per_s,
                           in.solver.dt_s,
                           x_start,
                           beam.x_begin() + structure.end_transition_m(),
                           beam.x_end() - structure.end_transition_m(),
                           base.steps,
                           products};
  for (InteractionOutcome& o : out) o.result = base;
  InteractionBlock block(frame, inputs, keep_history, out);
  block.start();
  block.run();
  block.finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  return out;
}

PassageResult run_interaction_passage(const StructureModel& structure, const TrainModel& train, const InteractionInput& in,
                                      bool keep_history) {
  std::vector<InteractionOutcome> r = run_interaction_passages(structure, train, {in}, keep_history);
  if (r[0].error) std::rethrow_exception(r[0].error);
  return std::move(r[0].result);
}

double on_track_approach_m(const TrackInput& track, double train_length_m) {
  // The leading wheel starts approach_m before the bridge, the train behind it on the rail, the last wheel
  // where the transition ends. With the approach that long its default transition is min(12 m, after/2)
  // (StructureModel::build).
  const double transition = track.end_transition_m >= 0 ? track.end_transition_m : std::min(12.0, track.after_m / 2);
  return track.approach_m + train_length_m + transition;
}

double on_track_start_x_m(const StructureModel& structure, const TrainModel& train) {
  const double x = structure.running_beam().x_begin() + structure.end_transition_m() + train.length_m();
  if (x > structure.running_beam().x_end())
    throw std::invalid_argument("start on_track: the train (" + format_number(train.length_m()) +
                                " m) does not fit on the running beam before its end transition");
  return x;
}

SparseMatrix coupled_step_matrix(const StructureModel& structure, const TrainModel& train, double x_lead, double speed_m_per_s,
                                 const SolverSettings& solver) {
  const NewmarkRecurrence r = solver.scheme();
  CoupledSolver s(structure, train, /*naive_reference=*/true);
  s.set_coefficients(r.m0, r.c1, 1 - r.alpha_m);
  s.place_wheels(x_lead, IrregularityProfile{});
  s.compute_terms(speed_m_per_s);
  return s.assemble_whole();
}

ParkedModes parked_train_modes(const StructureModel& s, const TrainModel& t, double x_lead, int n_modes) {
  // Symmetric v = 0 system: [K_S + Σ k N Nᵀ, −k N Tᵀ; −k T Nᵀ, K_V], [M_S + Σ m N Nᵀ, 0; 0, M_V].
  if (!s.has_track() && s.bridge_beam().has_twist())  // the wheels on the deck's axis, not at e (issue 40)
    throw std::invalid_argument("a train parked on a bare deck with torsion (bridge.GJ_Nm2): give \"track\"");
  const int ns = s.n_dofs(), nv = t.n_dofs(), n = ns + nv;
  std::vector<Eigen::Triplet<double>> tk, tm, tb;
  auto copy = [](const SparseMatrix& m, int off, std::vector<Eigen::Triplet<double>>& out) {
    for (int c = 0; c < m.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(m, c); it; ++it) out.emplace_back(it.row() + off, it.col() + off, it.value());
  };
  copy(s.stiffness(), 0, tk);
  copy(s.mass(), 0, tm);
  copy(s.bridge_mass(), 0, tb);
  copy(t.stiffness(), ns, tk);
  copy(t.mass(), ns, tm);
  const BeamMesh& beam = s.running_beam();
  for (const Wheel& w : t.wheels()) {
    const double x = x_lead - w.offset_m;
    if (x < beam.x_begin() || x > beam.x_end()) continue;
    const DofCombination N = beam_field_at(beam, x, BeamField::displacement);
    for (int r = 0; r < 4; ++r) {
      if (N.dof[r] < 0) continue;
      for (int c = 0; c < 4; ++c)
        if (N.dof[c] >= 0) {
          tk.emplace_back(N.dof[r], N.dof[c], w.primary_stiffness_N_per_m * N.weight[r] * N.weight[c]);
          tm.emplace_back(N.dof[r], N.dof[c], w.mass_kg * N.weight[r] * N.weight[c]);
        }
      for (int i = 0; i < 2; ++i)
        if (w.attachment.dof[i] >= 0) {
          const double kc = -w.primary_stiffness_N_per_m * N.weight[r] * w.attachment.weight[i];
          tk.emplace_back(N.dof[r], ns + w.attachment.dof[i], kc);
          tk.emplace_back(ns + w.attachment.dof[i], N.dof[r], kc);
        }
    }
  }
  SparseMatrix K(n, n), M(n, n), MB(n, n);
  K.setFromTriplets(tk.begin(), tk.end());
  M.setFromTriplets(tm.begin(), tm.end());
  MB.setFromTriplets(tb.begin(), tb.end());
  const ModalResult modes = compute_modes(K, M, n_modes);
  ParkedModes out;
  out.frequencies_hz = modes.frequencies_hz;
  for (int k = 0; k < n_modes; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(k);
    out.bridge_mass_fraction.push_back(phi.dot(MB * phi));
    if (out.first_bridge_mode < 0 && out.bridge_mass_fraction.back() > 0.5) out.first_bridge_mode = k;
  }
  return out;
}

double concentrated_mass_frequency_hz(const StructureModel& s, const TrainModel& t, double x_lead) {
  const int n_try = std::min(s.n_dofs() - 1, 8);
  const ModalResult modes = compute_modes(s.stiffness(), s.mass(), n_try);
  for (int k = 0; k < n_try; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(k);
    if (phi.dot(s.bridge_mass() * phi) <= 0.5) continue;
    double added = 0.0;
    const BeamMesh& beam = s.running_beam();
    for (const Wheel& w : t.wheels()) {
      const double x = x_lead - w.offset_m;
      if (x < beam.x_begin() || x > beam.x_end()) continue;
      const double phi_x = beam_field_at(beam, x, BeamField::displacement).evaluate(phi);
      added += w.static_load_N / standard_gravity * phi_x * phi_x;
    }
    return modes.frequencies_hz[k] / std::sqrt(1.0 + added);
  }
  throw std::runtime_error("concentrated_mass_frequency_hz: no bridge-dominated mode among the lowest modes");
}

}  // namespace viaduct
