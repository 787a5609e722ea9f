#pragma once
// The coupled step's solve of the interaction passages (engine/coupled_passage.cpp): the wheels' places
// on the running beam and the coupled step matrix [A_SS A_SV; A_VS A_VV] at those places, solved exactly
// (the vehicles condensed, the wheels' rank-r term by Woodbury: engine/coupled_solver.cpp), k cases of a
// block at once. Internal to the engine (namespace detail): the passages are its interface.

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>
#include <vector>

#include "engine/irregularity.hpp"
#include "engine/newmark.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/structure.hpp"
#include "engine/substitution_kernels.hpp"
#include "engine/train_model.hpp"

namespace viaduct::detail {

// Where a wheel is at one instant: the running-beam element under it and its shape functions there.
struct WheelPlace {
  bool on_beam = false;
  int element = -1;
  std::array<int, 4> dof{-1, -1, -1, -1};
  std::array<double, 4> N{}, dN{}, ddN{};
  ProfileValue r;
};

template <class Vec>  // an Eigen vector or a raw array of the structure's state
double dot4(const std::array<double, 4>& w, const std::array<int, 4>& dof, const Vec& x) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i)
    if (dof[i] >= 0) s += w[i] * x[dof[i]];
  return s;
}

template <class Vec>  // an Eigen vector or a column of an interleaved block (NewmarkStateView::Strided)
double point_value(const VehiclePoint& p, const Vec& q) {
  double s = 0.0;
  for (int i = 0; i < 2; ++i)
    if (p.dof[i] >= 0) s += p.weight[i] * q[p.dof[i]];
  return s;
}

// The coupled step matrix at the current wheel places, solved exactly (the method: coupled_solver.cpp).
class CoupledSolver {
 public:
  // naive_reference: the published Matlab models' way (the whole system assembled and factorised every
  // step), the benchmarks' and tests' reference.
  CoupledSolver(const StructureModel& s, const TrainModel& t, bool naive_reference = false);

  // Newmark constants of the step matrix K + a0 M + a1 C (0, 0 for statics); `inertia` = 1 − α_m scales
  // the wheels' Coriolis and centripetal terms with their inertia (engine/newmark_recurrence.hpp).
  void set_coefficients(double a0, double a1, double inertia = 1.0);
  // Every wheel at x_lead − offset: its element, shape functions and (from `profile`) rail.
  void place_wheels(double x_lead, const IrregularityProfile& profile);
  const std::vector<WheelPlace>& places() const { return places_; }

  // The k cases of a block solve (issue 20): they share the wheel places and the speed, so the step
  // matrix, its factor and the Woodbury system; each brings its own right-hand side and state. The
  // structure's vectors are n × k interleaved (entry p of case c at [p k + c]).
  struct Block {
    int k = 1;
    double* F = nullptr;  // the structure's loads (the wheels' terms); the vehicles' condensation is added in place
    double* U = nullptr;  // Newmark step: the structure's state (u, w₁, w₂), advanced
    double* W1 = nullptr;
    double* W2 = nullptr;
    double* X = nullptr;                          // static solve: the structure's solution
    const Eigen::VectorXd* const* b_v = nullptr;  // per case: the vehicles' right-hand side
    Eigen::VectorXd* const* x_v = nullptr;        // per case: the vehicles' solution
    const char* active = nullptr;                 // per case (non-zero: active); an inactive case's F and state are zero
    double* max_abs_u = nullptr;                  // per case after a step: max |u_s|, NaN if any entry is NaN
  };

  // Solves [A_SS A_SV; A_VS A_VV] [x_s; x_v] = [b_s; b_v] at speed v for the current places.
  void solve(double v, const Eigen::VectorXd& b_s, const Eigen::VectorXd& b_v, Eigen::VectorXd& x_s, Eigen::VectorXd& x_v);
  // One Newmark step of k ≤ LdltFactor::max_block cases: b_s = F + M_S w₁ + C_S w₂ (the Newmark right-hand
  // side), whose products are taken inside the forward substitution, and the structure's state (u and
  // the next step's w₁, w₂: engine/newmark_recurrence.hpp) advanced to the solution inside the backward
  // one. Each case's arithmetic is that of a block of one (the shared parts are computed once, the rest
  // case by case in the same order).
  void step_block(double v, const NewmarkRecurrence& rec, const Block& b);

  // The wheels on the beam and their terms at speed v, for the current places (also what the reference
  // solver and assemble_whole read).
  void compute_terms(double v);
  // The whole coupled step matrix [A_SS A_SV; A_VS A_VV] (structure DOFs first) at the current places and
  // the speed of the last solve or compute_terms() call: the reference method's system.
  SparseMatrix assemble_whole() const;

 private:
  struct WheelTerms {
    std::array<double, 4> q{}, R{};  // q_a and R_a of the method (coupled_solver.cpp)
    double alpha = 0.0;              // k + a₁ c
  };
  // The factorised path: a static solve into X (rec null, w₁ = w₂ = 0) or a Newmark step into the state.
  void solve_block(double v, const Block& blk, const NewmarkRecurrence* rec);
  // The Woodbury correction of k interleaved columns z (forward half done): the r × r system is built
  // and eliminated once; its right-hand sides and the correction are per column.
  void woodbury(double* z, int k);
  WheelTerms terms_of(int j, double v) const;
  // x[dof · stride] += weight · value at the point's DOFs (stride k: one column of an interleaved block).
  static void add_attachment(const VehiclePoint& p, double value, double* x, int stride);
  // The elimination-tree paths of the DOFs under wheel j, recomputed when it enters another element.
  void update_paths(int j);
  // (A₀⁻¹) between the DOFs under wheels ja (rows) and jb (columns), 4 × 4 row-major.
  const double* block(int ja, int jb);
  // The published Matlab models' way, kept as the benchmarks' and tests' reference: assemble the whole
  // coupled system [A_SS A_SV; A_VS A_VV] from triplets, analyse, factorise and solve it (UMFPACK, as
  // MATLAB's backslash does), every step.
  void solve_rebuilding(const Eigen::VectorXd& b_s, const Eigen::VectorXd& b_v, Eigen::VectorXd& x_s, Eigen::VectorXd& x_v);

 private:
  const StructureModel& s_;
  const TrainModel& t_;
  bool naive_ = false;
  double a0_ = 0.0, a1_ = 0.0, inertia_ = 1.0;
  SparseMatrix A0_, Avv_;
  NewmarkSystem system_;  // the track–bridge step matrix A₀ (METIS: short paths for entries of A₀⁻¹), M_S and C_S
  LdltFactor vehicle_;
  Eigen::MatrixXd G_;
  std::vector<std::vector<int>> partners_;
  std::vector<WheelPlace> places_;
  std::vector<WheelTerms> wheel_terms_;
  std::vector<int> on_, position_in_on_;
  int depth_cap_ = 0;
  std::vector<int> path_node_, path_depth_, path_element_;
  std::vector<double> path_y_, path_yd_;
  std::vector<double> blocks_;
  std::vector<long> block_stamp_;
  std::vector<double> small_, phi_r_, small_rhs_, r_dot_x0_;
  kernels::BlockVector z_;             // k columns interleaved
  kernels::BlockVector vb_, vz_, vy_;  // the vehicles' right-hand sides, forward half and solution: k columns interleaved
  Eigen::VectorXd zero_s_, f_static_;
};

}  // namespace viaduct::detail
