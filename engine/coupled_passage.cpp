#include "engine/coupled_passage.hpp"

#include <umfpack.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "engine/divergence.hpp"
#include "engine/energy_balance.hpp"
#include "engine/json_input.hpp"  // format_number
#include "engine/modes.hpp"
#include "engine/section_recorder.hpp"
#include "engine/sparse_ldlt.hpp"

namespace viaduct {
namespace {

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

double point_value(const VehiclePoint& p, const Eigen::VectorXd& q) {
  double s = 0.0;
  for (int i = 0; i < 2; ++i)
    if (p.dof[i] >= 0) s += p.weight[i] * q[p.dof[i]];
  return s;
}

// Dense r × r Gaussian elimination with partial pivoting in place (row-major, leading dimension ld),
// then one solve: the Woodbury capacitance system, a few dozen unknowns (wheels on the model).
bool solve_small_in_place(double* S, int r, int ld, double* rhs) {
  for (int k = 0; k < r; ++k) {
    int piv = k;
    for (int i = k + 1; i < r; ++i)
      if (std::abs(S[i * ld + k]) > std::abs(S[piv * ld + k])) piv = i;
    if (S[piv * ld + k] == 0.0) return false;
    if (piv != k) {
      for (int c = 0; c < r; ++c) std::swap(S[k * ld + c], S[piv * ld + c]);
      std::swap(rhs[k], rhs[piv]);
    }
    const double inv = 1.0 / S[k * ld + k];
    for (int i = k + 1; i < r; ++i) {
      const double f = S[i * ld + k] * inv;
      if (f == 0.0) continue;
      for (int c = k + 1; c < r; ++c) S[i * ld + c] -= f * S[k * ld + c];
      rhs[i] -= f * rhs[k];
    }
  }
  for (int k = r - 1; k >= 0; --k) {
    double s = rhs[k];
    for (int c = k + 1; c < r; ++c) s -= S[k * ld + c] * rhs[c];
    rhs[k] = s / S[k * ld + k];
  }
  return true;
}

// The coupled step matrix at the current wheel places, solved exactly (see coupled_passage.hpp).
//
// With the vehicles condensed (A_VV constant), the structure's step matrix is
//   A = A₀ + Σ_a N_a w_aᵀ,   w_a = q_a − α_a Σ_c G_ac R_c,
// A₀ = K + a₀M + a₁C the constant track–bridge matrix, N_a the shape functions under wheel a, q_a its
// own inertia, Coriolis, centripetal and primary-suspension terms, R_c = α_c N_c + β_c N'_c the row through
// which the structure drives wheel c's suspension, G = Tᵀ A_VV⁻¹ T the condensed vehicles' compliance
// between wheel attachments. A is A₀ plus a rank-r term (r wheels on the model), so by Woodbury
//   x = x₀ − A₀⁻¹ U t,   (I + Wᵀ A₀⁻¹ U) t = Wᵀ x₀,   x₀ = A₀⁻¹ b,
// with A₀ factorised once per passage (nested dissection: a shallow elimination tree). A step costs one
// solve with that factor, split in its forward and backward halves, plus an r × r system. Its entries need
// only (A₀⁻¹) between the DOFs under two wheels, and x₀ only under the wheels: both are sums along the
// elimination-tree paths of those DOFs (sparse_ldlt.hpp), kept until a wheel changes element, and the
// correction A₀⁻¹ U t enters the forward half along the same paths.
class CoupledSolver {
 public:
  CoupledSolver(const StructureModel& s, const TrainModel& t, bool naive_reference = false)
      : s_(s), t_(t), naive_(naive_reference) {
    const int nw = static_cast<int>(t.wheels().size());
    places_.resize(nw);
    on_.reserve(nw);
    wheel_terms_.resize(nw);
    small_.resize(static_cast<std::size_t>(nw) * nw);
    phi_r_.resize(static_cast<std::size_t>(nw) * nw);
    small_rhs_.resize(nw);
    r_dot_x0_.resize(nw);
    blocks_.assign(static_cast<std::size_t>(nw) * nw * 16, 0.0);
    block_stamp_.assign(static_cast<std::size_t>(nw) * nw, -1);
    path_element_.assign(nw, -1);
    partners_.resize(nw);
    position_in_on_.assign(nw, -1);
    const int ns = s.n_dofs(), nv = t.n_dofs();
    z_.resize(ns);
    rhs_s_.resize(ns);
    y_.resize(nv);
    rhs_v_.resize(nv);
  }

  // Newmark constants of the step matrix K + a0 M + a1 C (0, 0 for statics); `inertia` = 1 − α_m scales
  // the wheels' Coriolis and centripetal terms with their inertia (engine/newmark_recurrence.hpp).
  void set_coefficients(double a0, double a1, double inertia = 1.0) {
    a0_ = a0;
    a1_ = a1;
    inertia_ = inertia;
    A0_ = s_.stiffness() + a0 * s_.mass() + a1 * s_.damping();
    A0_.makeCompressed();
    Avv_ = t_.stiffness() + a0 * t_.mass() + a1 * t_.damping();
    Avv_.makeCompressed();
    if (naive_) return;
    paths_ = LdltFactor(A0_, FillOrdering::metis, "interaction: the track-bridge step matrix");
    vehicle_ = LdltFactor(Avv_, FillOrdering::amd, "interaction: the vehicles' step matrix");
    inertia_damping_ = PermutedPairRows(s_.mass(), s_.damping(), paths_.permutation());
    // G = Tᵀ A_VV⁻¹ T, one vehicle solve per wheel; exactly zero between wheels of uncoupled vehicles.
    const auto& wheels = t_.wheels();
    const int nw = static_cast<int>(wheels.size()), nv = t_.n_dofs();
    G_.setZero(nw, nw);
    Eigen::VectorXd e(nv), col(nv);
    for (int j = 0; j < nw; ++j) {
      e.setZero();
      add_attachment(wheels[j].attachment, 1.0, e);
      vehicle_.solve(e, col);
      for (int l = 0; l < nw; ++l) G_(l, j) = point_value(wheels[l].attachment, col);
    }
    for (int j = 0; j < nw; ++j) {
      partners_[j].clear();
      for (int l = 0; l < nw; ++l)
        if (G_(j, l) != 0.0) partners_[j].push_back(l);
    }
    depth_cap_ = paths_.max_depth() + 1;
    path_node_.assign(static_cast<std::size_t>(nw) * 4 * depth_cap_, -1);
    path_y_.assign(path_node_.size(), 0.0);
    path_yd_.assign(path_node_.size(), 0.0);
    path_depth_.assign(static_cast<std::size_t>(nw) * 4, -1);
    std::fill(path_element_.begin(), path_element_.end(), -1);
    std::fill(block_stamp_.begin(), block_stamp_.end(), -1);
  }

  void place_wheels(double x_lead, const IrregularityProfile& profile) {
    const BeamMesh& beam = s_.running_beam();
    for (std::size_t j = 0; j < places_.size(); ++j) {
      WheelPlace& p = places_[j];
      const double x = x_lead - t_.wheels()[j].offset_m;
      p.r = profile.at(x);
      p.on_beam = x >= beam.x_begin() && x <= beam.x_end();
      if (!p.on_beam) continue;
      double xi = 0.0;
      p.element = beam.element_at(x, &xi);
      p.dof = beam.element_dofs(p.element);
      const HermiteShape sh = hermite_shape(xi, beam.node_x[p.element + 1] - beam.node_x[p.element]);
      p.N = sh.N;
      p.dN = sh.dN;
      p.ddN = sh.ddN;
    }
  }
  const std::vector<WheelPlace>& places() const { return places_; }

  // Solves [A_SS A_SV; A_VS A_VV] [x_s; x_v] = [b_s; b_v] at speed v for the current places.
  void solve(double v, const Eigen::VectorXd& b_s, const Eigen::VectorXd& b_v, Eigen::VectorXd& x_s,
             Eigen::VectorXd& x_v) {
    if (naive_) {
      compute_terms(v);
      return solve_rebuilding(b_s, b_v, x_s, x_v);
    }
    zero_s_.setZero(b_s.size());
    const Eigen::Map<const Eigen::VectorXd> zero(zero_s_.data(), zero_s_.size());
    solve_fast(v, b_s, zero, zero, b_v, &x_s, x_v, nullptr);
  }
  // One Newmark step: the same with b_s = f_s + M_S w₁ + C_S w₂ (the Newmark right-hand side), whose
  // products are taken inside the forward substitution, and the structure's state (u and the next
  // step's w₁, w₂: engine/newmark_recurrence.hpp) advanced to the solution inside the backward one.
  // Returns max |u_s| after the step, NaN if any entry is NaN.
  double step(double v, const Eigen::VectorXd& f_s, const NewmarkRecurrence& rec, double* u, double* w1_state,
              double* w2_state, const Eigen::VectorXd& b_v, Eigen::VectorXd& x_v) {
    const int ns = s_.n_dofs();
    const Eigen::Map<const Eigen::VectorXd> w1(w1_state, ns), w2(w2_state, ns);
    if (naive_) {
      compute_terms(v);
      Eigen::VectorXd b_s = f_s + s_.mass() * w1 + s_.damping() * w2, x_s;
      solve_rebuilding(b_s, b_v, x_s, x_v);
      double worst = 0.0;
      for (int p = 0; p < ns; ++p) {
        LdltFactor::newmark_update(rec, u, w1_state, w2_state, p, x_s[p]);
        const double m = std::abs(x_s[p]);
        worst = (m > worst || m != m) ? m : worst;
      }
      return worst;
    }
    return solve_fast(v, f_s, w1, w2, b_v, nullptr, x_v, &rec, u, w1_state, w2_state);
  }

 private:
  // The factorised path of both: finishes into x_s (static solve) or into the Newmark state.
  double solve_fast(double v, const Eigen::VectorXd& f_s, const Eigen::Map<const Eigen::VectorXd>& w1,
                    const Eigen::Map<const Eigen::VectorXd>& w2, const Eigen::VectorXd& b_v, Eigen::VectorXd* x_s,
                    Eigen::VectorXd& x_v, const NewmarkRecurrence* rec, double* u = nullptr, double* w1_state = nullptr,
                    double* w2_state = nullptr) {
    compute_terms(v);
    const int r = static_cast<int>(on_.size());
    // Condense the vehicles: y = A_VV⁻¹ b_v; b = b_s + Σ α_a N_a (T_aᵀ y).
    vehicle_.solve(b_v, y_);
    rhs_s_ = f_s;
    for (int j : on_) {
      const WheelPlace& p = places_[j];
      const double f = wheel_terms_[j].alpha * point_value(t_.wheels()[j].attachment, y_);
      for (int i = 0; i < 4; ++i)
        if (p.dof[i] >= 0) rhs_s_[p.dof[i]] += p.N[i] * f;
    }
    // One solve with the constant factor, split: z = L⁻¹ P b; the entries of x₀ = A₀⁻¹ b under the wheels
    // from z along their paths; the Woodbury correction −A₀⁻¹ U t enters z along the same paths (L⁻¹ P U
    // lives on them); then the backward half.
    paths_.forward_newmark(inertia_damping_, rhs_s_, w1, w2, z_);
    if (r > 0) {
      for (int j : on_) update_paths(j);
      for (int a = 0; a < r; ++a) {
        const int ja = on_[a];
        const WheelTerms& wa = wheel_terms_[ja];
        double x0[4];
        for (int i = 0; i < 4; ++i) {
          const int dp = path_depth_[4 * ja + i];
          const std::size_t at = (static_cast<std::size_t>(ja) * 4 + i) * depth_cap_;
          x0[i] = dp < 0 ? 0.0 : LdltFactor::path_sum(&path_node_[at], &path_yd_[at], dp, z_);
        }
        r_dot_x0_[a] = wa.R[0] * x0[0] + wa.R[1] * x0[1] + wa.R[2] * x0[2] + wa.R[3] * x0[3];
        small_rhs_[a] = wa.q[0] * x0[0] + wa.q[1] * x0[1] + wa.q[2] * x0[2] + wa.q[3] * x0[3];
        // Φ_R(a, b) = R_aᵀ A₀⁻¹ N_b; S(a, b) = δ_ab + q_aᵀ A₀⁻¹ N_b − α_a Σ_c G_ac Φ_R(c, b).
        for (int b = 0; b < r; ++b) {
          const double* B = block(ja, on_[b]);
          const auto& Nb = places_[on_[b]].N;
          double q_bn = 0.0, r_bn = 0.0;
          for (int i = 0; i < 4; ++i) {
            const double bn = B[4 * i] * Nb[0] + B[4 * i + 1] * Nb[1] + B[4 * i + 2] * Nb[2] + B[4 * i + 3] * Nb[3];
            q_bn += wa.q[i] * bn;
            r_bn += wa.R[i] * bn;
          }
          small_[a * r + b] = (a == b ? 1.0 : 0.0) + q_bn;
          phi_r_[a * r + b] = r_bn;
        }
      }
      for (int a = 0; a < r; ++a) position_in_on_[on_[a]] = a;
      for (int a = 0; a < r; ++a) {
        const int ja = on_[a];
        const double alpha = wheel_terms_[ja].alpha;
        for (int jc : partners_[ja]) {  // wheels of the same vehicle (or articulated set)
          const int c = position_in_on_[jc];
          if (c < 0) continue;
          const double g = G_(ja, jc);
          for (int b = 0; b < r; ++b) small_[a * r + b] -= alpha * g * phi_r_[c * r + b];
          small_rhs_[a] -= alpha * g * r_dot_x0_[c];
        }
      }
      for (int a = 0; a < r; ++a) position_in_on_[on_[a]] = -1;
      if (!solve_small_in_place(small_.data(), r, r, small_rhs_.data()))
        throw std::runtime_error("interaction: the coupled step matrix is singular");
      // z ← z − L⁻¹ P (Σ_b N_b t_b).
      for (int b = 0; b < r; ++b) {
        const int jb = on_[b];
        const WheelPlace& p = places_[jb];
        for (int i = 0; i < 4; ++i) {
          const int dp = path_depth_[4 * jb + i];
          if (dp < 0) continue;
          const double f = p.N[i] * small_rhs_[b];
          const std::size_t at = (static_cast<std::size_t>(jb) * 4 + i) * depth_cap_;
          for (int d = 0; d <= dp; ++d) z_[path_node_[at + d]] -= f * path_y_[at + d];
        }
      }
    }
    double worst = 0.0;
    const double* xs = nullptr;
    if (rec) {
      worst = paths_.backward_newmark(z_, *rec, u, w1_state, w2_state);
      xs = u;
    } else {
      paths_.backward(z_, *x_s);
      xs = x_s->data();
    }
    // Back-substitute the vehicles: x_v = A_VV⁻¹ (b_v + Σ_a T_a (R_a·x_s)).
    rhs_v_ = b_v;
    for (int j : on_) add_attachment(t_.wheels()[j].attachment, dot4(wheel_terms_[j].R, places_[j].dof, xs), rhs_v_);
    vehicle_.solve(rhs_v_, x_v);
    return worst;
  }

 private:
  struct WheelTerms {
    std::array<double, 4> q{}, R{};  // q_a and R_a of the class comment
    double alpha = 0.0;              // k + a₁ c
  };
  WheelTerms terms_of(int j, double v) const {
    const WheelPlace& p = places_[j];
    const Wheel& w = t_.wheels()[j];
    const double m = w.mass_kg, k = w.primary_stiffness_N_per_m, c = w.primary_damping_Ns_per_m;
    WheelTerms out;
    out.alpha = k + a1_ * c;
    for (int i = 0; i < 4; ++i) {
      // Wheel inertia with its Coriolis (2v N') and centripetal (v² N'') terms, and the primary suspension
      // seen from the wheel: m (a₀N + (1 − α_m)(2v a₁N' + v²N'')) + c (a₁N + vN') + k N (a₀ holds its 1 − α_m).
      out.q[i] = m * (a0_ * p.N[i] + 2 * v * (inertia_ * a1_) * p.dN[i] + v * v * inertia_ * p.ddN[i]) +
                 c * (a1_ * p.N[i] + v * p.dN[i]) + k * p.N[i];
      out.R[i] = out.alpha * p.N[i] + c * v * p.dN[i];
    }
    return out;
  }
  static void add_attachment(const VehiclePoint& p, double value, Eigen::VectorXd& x) {
    for (int i = 0; i < 2; ++i)
      if (p.dof[i] >= 0) x[p.dof[i]] += p.weight[i] * value;
  }

  // The elimination-tree paths of the DOFs under wheel j, recomputed when it enters another element.
  void update_paths(int j) {
    const WheelPlace& p = places_[j];
    if (path_element_[j] == p.element) return;
    path_element_[j] = p.element;
    for (int i = 0; i < 4; ++i) {
      const std::size_t at = (static_cast<std::size_t>(j) * 4 + i) * depth_cap_;
      path_depth_[4 * j + i] =
          p.dof[i] < 0 ? -1 : paths_.inverse_path(p.dof[i], &path_node_[at], &path_y_[at], &path_yd_[at]);
    }
  }
  // (A₀⁻¹) between the DOFs under wheels ja (rows) and jb (columns), 4 × 4 row-major.
  const double* block(int ja, int jb) {
    const int nw = static_cast<int>(places_.size());
    const std::size_t at = static_cast<std::size_t>(ja) * nw + jb;
    const long stamp = static_cast<long>(places_[ja].element) * (s_.running_beam().n_elements() + 1) + places_[jb].element;
    double* B = &blocks_[16 * at];
    if (block_stamp_[at] == stamp) return B;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k) {
        const int dp = path_depth_[4 * ja + i], dq = path_depth_[4 * jb + k];
        if (dp < 0 || dq < 0) {
          B[4 * i + k] = 0.0;
          continue;
        }
        const std::size_t pi = (static_cast<std::size_t>(ja) * 4 + i) * depth_cap_;
        const std::size_t qk = (static_cast<std::size_t>(jb) * 4 + k) * depth_cap_;
        B[4 * i + k] = LdltFactor::inverse_entry(&path_node_[pi], &path_yd_[pi], dp, &path_node_[qk], &path_y_[qk], dq);
      }
    block_stamp_[at] = stamp;
    // A₀⁻¹ is symmetric: the block seen from wheel jb is the transpose.
    const std::size_t mirror = static_cast<std::size_t>(jb) * nw + ja;
    if (mirror != at) {
      double* T = &blocks_[16 * mirror];
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) T[4 * k + i] = B[4 * i + k];
      block_stamp_[mirror] = static_cast<long>(places_[jb].element) * (s_.running_beam().n_elements() + 1) +
                             places_[ja].element;
    }
    return B;
  }

  // The published Matlab models' way, kept as the benchmarks' and tests' reference: assemble the whole
  // coupled system [A_SS A_SV; A_VS A_VV] from triplets, analyse, factorise and solve it (UMFPACK, as
  // MATLAB's backslash does), every step.
  void solve_rebuilding(const Eigen::VectorXd& b_s, const Eigen::VectorXd& b_v, Eigen::VectorXd& x_s,
                        Eigen::VectorXd& x_v) {
    const int ns = s_.n_dofs(), nv = t_.n_dofs(), n = ns + nv;
    const SparseMatrix A = assemble_whole();
    // MATLAB's backslash on a sparse unsymmetric matrix: UMFPACK, analysis and factorisation every call.
    const int* Ap = A.outerIndexPtr();
    const int* Ai = A.innerIndexPtr();
    const double* Ax = A.valuePtr();
    void* symbolic = nullptr;
    void* numeric = nullptr;
    Eigen::VectorXd b(n), x(n);
    b << b_s, b_v;
    bool ok = umfpack_di_symbolic(n, n, Ap, Ai, Ax, &symbolic, nullptr, nullptr) == UMFPACK_OK &&
              umfpack_di_numeric(Ap, Ai, Ax, symbolic, &numeric, nullptr, nullptr) == UMFPACK_OK &&
              umfpack_di_solve(UMFPACK_A, Ap, Ai, Ax, x.data(), b.data(), numeric, nullptr, nullptr) == UMFPACK_OK;
    if (numeric) umfpack_di_free_numeric(&numeric);
    if (symbolic) umfpack_di_free_symbolic(&symbolic);
    if (!ok) throw std::runtime_error("interaction (reference solver): the coupled step matrix is singular");
    x_s = x.head(ns);
    x_v = x.tail(nv);
  }

 public:
  // The whole coupled step matrix [A_SS A_SV; A_VS A_VV] (structure DOFs first) at the current places and
  // the speed of the last solve or terms() call: the reference method's system.
  void compute_terms(double v) {
    on_.clear();
    for (std::size_t j = 0; j < places_.size(); ++j)
      if (places_[j].on_beam) on_.push_back(static_cast<int>(j));
    for (int j : on_) wheel_terms_[j] = terms_of(j, v);
  }
  SparseMatrix assemble_whole() const {
    const int ns = s_.n_dofs(), nv = t_.n_dofs(), n = ns + nv;
    std::vector<Eigen::Triplet<double>> trip;
    for (int c = 0; c < A0_.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(A0_, c); it; ++it) trip.emplace_back(it.row(), it.col(), it.value());
    for (int c = 0; c < Avv_.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(Avv_, c); it; ++it) trip.emplace_back(ns + it.row(), ns + it.col(), it.value());
    for (int j : on_) {
      const WheelPlace& p = places_[j];
      const WheelTerms& w = wheel_terms_[j];
      const VehiclePoint& att = t_.wheels()[j].attachment;
      for (int r = 0; r < 4; ++r) {
        if (p.dof[r] < 0) continue;
        for (int c = 0; c < 4; ++c)
          if (p.dof[c] >= 0) trip.emplace_back(p.dof[r], p.dof[c], p.N[r] * w.q[c]);  // A_SS: N_a q_aᵀ
        for (int i = 0; i < 2; ++i)
          if (att.dof[i] >= 0) {
            trip.emplace_back(p.dof[r], ns + att.dof[i], -w.alpha * p.N[r] * att.weight[i]);  // A_SV = −α N Tᵀ
            trip.emplace_back(ns + att.dof[i], p.dof[r], -att.weight[i] * w.R[r]);            // A_VS = −T Rᵀ
          }
      }
    }
    SparseMatrix A(n, n);
    A.setFromTriplets(trip.begin(), trip.end());
    A.makeCompressed();
    return A;
  }

 private:
  const StructureModel& s_;
  const TrainModel& t_;
  bool naive_ = false;
  double a0_ = 0.0, a1_ = 0.0, inertia_ = 1.0;
  SparseMatrix A0_, Avv_;
  LdltFactor paths_, vehicle_;
  PermutedPairRows inertia_damping_;  // M_S, C_S by rows in paths_' order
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
  Eigen::VectorXd z_, rhs_s_, y_, rhs_v_, zero_s_;
};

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
template <class Velocities, class Accelerations>  // Eigen vectors or a NewmarkStateView's readers
WheelMotion chain_rule_motion(const WheelPlace& p, double v, const Eigen::VectorXd& us, const Velocities& vs,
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

PassageResult run_interaction_passage(const StructureModel& structure, const TrainModel& train,
                                      const InteractionInput& in, bool keep_history) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double v = in.speed_m_per_s;
  if (!(v > 0)) throw std::invalid_argument("speed must be > 0");
  const SolverSettings& st = in.solver;
  for (int k : in.outputs.vehicle_histories)
    if (k < 0 || k >= static_cast<int>(train.vehicles().size()))
      throw std::invalid_argument("outputs.vehicles: vehicle " + std::to_string(k) + " does not exist (train has " +
                                  std::to_string(train.vehicles().size()) + ")");
  for (int j : in.outputs.wheel_histories)
    if (j < 0 || j >= static_cast<int>(train.wheels().size()))
      throw std::invalid_argument("outputs.wheels: wheel " + std::to_string(j) + " does not exist (train has " +
                                  std::to_string(train.wheels().size()) + ")");
  SectionRecorder recorder(structure, in.outputs);
  const BeamMesh& beam = structure.running_beam();
  const double x_start = std::isnan(in.start_x_m) ? beam.x_begin() : in.start_x_m;

  PassageResult res;
  res.analysis = "interaction";
  res.dofs = structure.n_dofs() + train.n_dofs();
  res.dt_s = st.dt_s;
  res.solver = st;
  res.speed_m_per_s = v;
  res.rayleigh = structure.rayleigh();
  res.duration_s = std::isnan(in.duration_s) ? (beam.x_end() - x_start + train.length_m()) / v + st.free_vibration_s
                                             : in.duration_s;
  {
    // Bounded before the cast (a step count beyond int returned all-zero peaks, issue 18).
    const double steps = std::ceil(res.duration_s / st.dt_s - 1e-9);
    if (!(steps >= 1 && steps <= 2.0e8))
      throw std::invalid_argument("passage of " + std::to_string(res.duration_s) + " s at dt = " + std::to_string(st.dt_s) +
                                  " s: " + std::to_string(steps) + " steps, expected 1 to 2e8");
    res.steps = static_cast<int>(steps);
  }

  const double dt = st.dt_s;
  const NewmarkRecurrence recurrence(dt, st.newmark_beta, st.newmark_gamma, st.alpha_m());
  // Inertia constants (w₁ = m0 u + m2 u̇ + m3 ü; plain Newmark: c0, c2, c3) and the Bossak α_m.
  const double m0 = recurrence.m0, m2 = recurrence.m2, m3 = recurrence.m3, am = recurrence.alpha_m;
  const double c0 = recurrence.c0, c1 = recurrence.c1, c2 = recurrence.c2, c3 = recurrence.c3, c4 = recurrence.c4,
               c5 = recurrence.c5, c6 = recurrence.c6, c7 = recurrence.c7;
  const int ns = structure.n_dofs(), nv = train.n_dofs();

  // Start at rest in the static equilibrium of the coupled system (train on the approach).
  CoupledSolver solver(structure, train, in.reference_rebuild_every_step);
  solver.set_coefficients(0.0, 0.0);
  solver.place_wheels(x_start, in.irregularity);
  Eigen::VectorXd bs = Eigen::VectorXd::Zero(ns), bv;
  static_rhs(train, solver.places(), bs, bv);
  Eigen::VectorXd us, uv;
  solver.solve(0.0, bs, bv, us, uv);
  Eigen::VectorXd vs = Eigen::VectorXd::Zero(ns);
  if (in.initial_structure_velocity.size() == ns) vs = in.initial_structure_velocity;
  else if (in.initial_structure_velocity.size() != 0)
    throw std::invalid_argument("initial_structure_velocity: expected one value per structure DOF");
  // The structure's state is (u, w₁, w₂) (engine/newmark_recurrence.hpp), advanced inside the solve
  // (LdltFactor::backward_newmark); u̇ and ü are read from it where needed. At rest: ü = 0.
  Eigen::VectorXd w1s = m0 * us + m2 * vs, w2s = c1 * us + c4 * vs;
  const NewmarkStateView structure_state{us.data(), w1s.data(), w2s.data(), &recurrence};
  Eigen::VectorXd vv = Eigen::VectorXd::Zero(nv), av = Eigen::VectorXd::Zero(nv);
  solver.set_coefficients(m0, c1, 1 - am);

  // Outputs.
  const auto& wheels = train.wheels();
  res.vehicles.resize(train.vehicles().size());
  for (std::size_t k = 0; k < res.vehicles.size(); ++k) {
    res.vehicles[k].name = train.vehicles()[k].name;
    res.vehicles[k].min_contact_force_N = std::numeric_limits<double>::infinity();
    res.vehicles[k].max_contact_force_N = -std::numeric_limits<double>::infinity();
  }
  res.wheels.assign(train.wheels().size(), WheelExtremes{std::numeric_limits<double>::infinity(),
                                                          -std::numeric_limits<double>::infinity()});
  const int every = std::max(1, in.outputs.history_every);
  if (keep_history) {
    auto& cols = res.history.columns;
    cols.push_back("t_s");
    recorder.add_columns(cols);
    for (int k : in.outputs.vehicle_histories) {
      cols.push_back("body_a_ms2@vehicle=" + std::to_string(k));
      if (!train.vehicles()[k].bogie_z.empty()) cols.push_back("bogie_a_ms2@vehicle=" + std::to_string(k));
    }
    for (int j : in.outputs.wheel_histories) cols.push_back("contact_N@wheel=" + std::to_string(j));
  }
  std::vector<double> contact(wheels.size(), 0.0);
  std::vector<WheelMotion> motion(wheels.size());
  const double measured_from = beam.x_begin() + structure.end_transition_m();
  const double measured_to = beam.x_end() - structure.end_transition_m();
  // Wheel j's position at t, and whether it is in the measured zone (on the rail, outside its end
  // transitions, which are numerical buffers): contact extremes and the energy bound are taken there.
  auto wheel_x = [&](int j, double t) { return x_start + v * t - wheels[j].offset_m; };
  auto measured = [&](double x) { return x >= measured_from && x <= measured_to; };
  auto record = [&](int step, double t) {
    std::vector<double>* row = (keep_history && step % every == 0) ? &res.history.values : nullptr;
    if (row) row->push_back(t);
    recorder.record(us, structure_state, row);
    for (std::size_t k = 0; k < train.vehicles().size(); ++k) {
      const VehicleDofs& vd = train.vehicles()[k];
      VehicleExtremes& e = res.vehicles[k];
      e.max_abs_body_acceleration_ms2 = std::max(e.max_abs_body_acceleration_ms2, std::abs(av[vd.body_z]));
      for (int z : vd.bogie_z) e.max_abs_bogie_acceleration_ms2 = std::max(e.max_abs_bogie_acceleration_ms2, std::abs(av[z]));
    }
    for (std::size_t j = 0; j < wheels.size(); ++j) {
      const WheelPlace& p = solver.places()[j];
      motion[j] = chain_rule_motion(p, v, us, structure_state.velocity(), structure_state.acceleration());
      contact[j] = contact_force(wheels[j], motion[j], uv, vv);
      if (!p.on_beam || !measured(wheel_x(static_cast<int>(j), t))) continue;
      WheelExtremes& we = res.wheels[j];
      we.min_contact_force_N = std::min(we.min_contact_force_N, contact[j]);
      we.max_contact_force_N = std::max(we.max_contact_force_N, contact[j]);
      VehicleExtremes& e = res.vehicles[wheels[j].vehicle];
      e.min_contact_force_N = std::min(e.min_contact_force_N, contact[j]);
      e.max_contact_force_N = std::max(e.max_contact_force_N, contact[j]);
      e.max_unloading_ratio = std::max(e.max_unloading_ratio, (wheels[j].static_load_N - contact[j]) / wheels[j].static_load_N);
      if (contact[j] < 0 && !res.contact_loss.occurred) res.contact_loss = {true, t, static_cast<int>(j), contact[j]};
    }
    if (row) {
      for (int k : in.outputs.vehicle_histories) {
        const VehicleDofs& vd = train.vehicles()[k];
        row->push_back(av[vd.body_z]);
        if (!vd.bogie_z.empty()) row->push_back(av[vd.bogie_z.front()]);
      }
      for (int j : in.outputs.wheel_histories) row->push_back(contact[j]);
    }
  };
  record(0, 0.0);

  // The energy balance (engine/energy_balance.hpp), kept step by step and checked every few steps: a
  // passage whose moving contact creates energy has left the physics and ends as diverged.
  const int nw = static_cast<int>(wheels.size());
  Eigen::VectorXd tmp_s(ns), dv(nv), tmp_v(nv);
  // Kinetic and strain energy of the present state: structure, vehicles, wheels, primary springs
  // (K_V holds ½ k z_b² of each; the rest of ½ k (z_b − z_w)² is added per wheel).
  auto energies = [&](double& kinetic, double& strain) {
    for (int i = 0; i < ns; ++i) vs[i] = structure_state.velocity()[i];
    tmp_s.noalias() = structure.mass() * vs;
    kinetic = 0.5 * vs.dot(tmp_s);
    tmp_s.noalias() = structure.stiffness() * us;
    strain = 0.5 * us.dot(tmp_s);
    tmp_v.noalias() = train.mass() * vv;
    kinetic += 0.5 * vv.dot(tmp_v);
    tmp_v.noalias() = train.stiffness() * uv;
    strain += 0.5 * uv.dot(tmp_v);
    for (int j = 0; j < nw; ++j) {
      const Wheel& w = wheels[j];
      kinetic += 0.5 * w.mass_kg * motion[j].dz * motion[j].dz;
      strain += w.primary_stiffness_N_per_m * motion[j].z * (0.5 * motion[j].z - point_value(w.attachment, uv));
    }
  };
  double weight = 0.0, kinetic = 0.0, strain = 0.0;
  for (const Wheel& w : wheels) weight += std::abs(w.static_load_N);
  energies(kinetic, strain);
  EnergyAccount energy(nw, dt, weight, kinetic, strain);
  auto check_energy = [&](double t) {
    energies(kinetic, strain);
    if (!energy.checkpoint(t, kinetic, strain)) return;
    const int j = energy.worst_wheel();
    throw DivergenceError("interaction passage diverged at t = " + format_number(t) + " s: the moving contact created " +
                              format_number(energy.created_J()) + " J, " +
                              format_number(100 * energy.created_J() / energy.balance().scale_J) +
                              " % of the energy exchanged (limit " + format_number(100 * energy_creation_limit) +
                              " %), most of it at wheel " + std::to_string(j) + " (" +
                              format_number(j >= 0 ? energy.created_by_J(j) : 0.0) + " J; contact force now " +
                              format_number(j >= 0 ? contact[j] : 0.0) + " N)",
                          t);
  };
  constexpr int balance_every = 64;  // steps between checks of the bound (each costs four matrix products)
  // A wheel's state at t_n for the step's increments: its element and shape functions, N_n·q_n, and
  // N_{n+1}·q_n once the wheels are placed at t_{n+1}.
  struct WheelBefore {
    std::array<double, 4> N{};
    std::array<int, 4> dof{-1, -1, -1, -1};
    bool on_beam = false;
    double rail_then = 0.0, rail_new_place = 0.0, contact = 0.0;
    WheelMotion motion;
  };
  std::vector<WheelBefore> before(static_cast<std::size_t>(nw));

  Eigen::VectorXd w1v(nv), w2v(nv), uv_new(nv), av_new(nv);
  for (int step = 1; step <= res.steps; ++step) {
    const double t = step * dt;
    for (int j = 0; j < nw; ++j) {
      const WheelPlace& p = solver.places()[j];
      before[j] = {p.N, p.dof, p.on_beam, p.on_beam ? dot4(p.N, p.dof, us) : 0.0, 0.0, contact[j], motion[j]};
    }
    solver.place_wheels(x_start + v * t, in.irregularity);
    for (int j = 0; j < nw; ++j) {
      const WheelPlace& p = solver.places()[j];
      if (p.on_beam) before[j].rail_new_place = dot4(p.N, p.dof, us);
    }
    // Newmark: (K + m0 M + c1 C)_{n+1} u_{n+1} = F_{n+1} + M_{n+1} (m0 u + m2 u̇ + m3 ü) + C_{n+1} (c1 u + c4 u̇ + c5 ü).
    w1v = m0 * uv + m2 * vv + m3 * av;
    w2v = c1 * uv + c4 * vv + c5 * av;
    bs.setZero();  // the wheels' terms; M w₁ + C w₂ are added inside the solve
    bv = train.gravity_force();
    bv.noalias() += train.mass() * w1v;
    bv.noalias() += train.damping() * w2v;
    for (std::size_t j = 0; j < wheels.size(); ++j) {
      const Wheel& w = wheels[j];
      const WheelPlace& p = solver.places()[j];
      const double m = w.mass_kg, k = w.primary_stiffness_N_per_m, c = w.primary_damping_Ns_per_m;
      // Vehicle side: the irregularity lifts the wheel end of the primary suspension; C_VS = −c T Nᵀ.
      double lift = k * p.r.z + c * v * p.r.dz;
      if (p.on_beam) lift -= c * dot4(p.N, p.dof, w2s);
      for (int i = 0; i < 2; ++i)
        if (w.attachment.dof[i] >= 0) bv[w.attachment.dof[i]] += w.attachment.weight[i] * lift;
      if (!p.on_beam) continue;
      // Structure side: wheel mass and damping terms of M_{n+1}, C_{n+1}, and the external forces
      // −N [m (g + v² r'') + k r + c v r'].
      double f = m * dot4(p.N, p.dof, w1s) + 2 * v * m * dot4(p.dN, p.dof, w2s) + c * dot4(p.N, p.dof, w2s) -
                 c * point_value(w.attachment, w2v) -
                 (m * (standard_gravity + v * v * p.r.ddz) + k * p.r.z + c * v * p.r.dz);
      if (am != 0.0) {
        // Bossak: the wheel's inertia m [(1 − α_m) z̈_{n+1} + α_m z̈_n]. The state's w₁ holds (1 − α_m) w₁ −
        // α_m ü_n of plain Newmark, so N·ü_n returns; the Coriolis and r'' terms scale by 1 − α_m, and the
        // wheel's own acceleration at t_n (its chain-rule z̈_n) enters with α_m.
        f += am * (m * dot4(p.N, p.dof, structure_state.acceleration()) - 2 * v * m * dot4(p.dN, p.dof, w2s) +
                   m * v * v * p.r.ddz - m * before[j].motion.ddz);
      }
      for (int i = 0; i < 4; ++i)
        if (p.dof[i] >= 0) bs[p.dof[i]] += p.N[i] * f;
    }
    const double max_abs_us = solver.step(v, bs, recurrence, us.data(), w1s.data(), w2s.data(), bv, uv_new);
    if (!(max_abs_us <= divergence_displacement_m) || !uv_new.allFinite())  // the first also catches NaN
      throw DivergenceError("interaction passage diverged (non-finite or unbounded state) at t = " +
                                std::to_string(t) + " s", t);
    // The vehicles: ü_{n+1} = c0 (u_{n+1} − u_n) − c2 u̇_n − c3 ü_n;  u̇_{n+1} = u̇_n + c6 ü_n + c7 ü_{n+1}.
    av_new = c0 * (uv_new - uv) - c2 * vv - c3 * av;
    vv += c6 * av + c7 * av_new;
    av.swap(av_new);
    dv = uv_new - uv;
    uv = uv_new;
    record(step, t);
    // The step's energy increments (engine/energy_balance.hpp): gravity on the bodies, and per wheel
    // its motion, contact force and rail increments N_n·Δq, N_{n+1}·Δq at both ends of the step.
    energy.add_gravity_work(train.gravity_force().dot(dv));
    for (int j = 0; j < nw; ++j) {
      const Wheel& w = wheels[j];
      const WheelPlace& p = solver.places()[j];
      const WheelBefore& b = before[j];
      WheelStep ws;
      ws.mass_kg = w.mass_kg;
      ws.damping_Ns_per_m = w.primary_damping_Ns_per_m;
      ws.z0 = b.motion.z, ws.dz0 = b.motion.dz, ws.ddz0 = b.motion.ddz;
      ws.z1 = motion[j].z, ws.dz1 = motion[j].dz, ws.ddz1 = motion[j].ddz;
      ws.contact0_N = b.contact;
      ws.contact1_N = contact[j];
      ws.rail_increment0_m = b.on_beam ? dot4(b.N, b.dof, us) - b.rail_then : 0.0;
      ws.rail_increment1_m = p.on_beam ? dot4(p.N, p.dof, us) - b.rail_new_place : 0.0;
      ws.bogie_increment_m = point_value(w.attachment, dv);
      ws.measured = b.on_beam && p.on_beam && measured(wheel_x(j, t - dt)) && measured(wheel_x(j, t));
      energy.add_wheel_step(j, ws);
    }
    if (step % balance_every == 0 || step == res.steps) check_energy(t);

    if (in.observer) {  // whole velocity vectors only for an observer
      for (int i = 0; i < ns; ++i) vs[i] = structure_state.velocity()[i];
      in.observer(t, us, vs, uv, vv);
    }
  }
  for (auto& e : res.vehicles)
    if (!std::isfinite(e.min_contact_force_N)) e.min_contact_force_N = e.max_contact_force_N = 0.0;
  for (auto& e : res.wheels)
    if (!std::isfinite(e.min_contact_force_N)) e.min_contact_force_N = e.max_contact_force_N = 0.0;
  res.energy = energy.balance();
  recorder.write_extremes(res);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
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

SparseMatrix coupled_step_matrix(const StructureModel& structure, const TrainModel& train, double x_lead,
                                 double speed_m_per_s, const SolverSettings& solver) {
  const NewmarkRecurrence r(solver.dt_s, solver.newmark_beta, solver.newmark_gamma, solver.alpha_m());
  CoupledSolver s(structure, train, /*naive_reference=*/true);
  s.set_coefficients(r.m0, r.c1, 1 - r.alpha_m);
  s.place_wheels(x_lead, IrregularityProfile{});
  s.compute_terms(speed_m_per_s);
  return s.assemble_whole();
}

ParkedModes parked_train_modes(const StructureModel& s, const TrainModel& t, double x_lead, int n_modes) {
  // Symmetric v = 0 system: [K_S + Σ k N Nᵀ, −k N Tᵀ; −k T Nᵀ, K_V], [M_S + Σ m N Nᵀ, 0; 0, M_V].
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
