#include "engine/coupled_solver.hpp"

#include <umfpack.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace viaduct::detail {
namespace {

// Dense r × r Gaussian elimination with partial pivoting in place (row-major, leading dimension ld),
// then the solve of m right-hand sides (rhs row-major r × m): the Woodbury capacitance system, a few dozen
// unknowns (wheels on the model). The pivots depend on S alone, so each column takes the operations of
// a one-column solve.
bool solve_small_in_place(double* S, int r, int ld, double* rhs, int m) {
  for (int k = 0; k < r; ++k) {
    int piv = k;
    for (int i = k + 1; i < r; ++i)
      if (std::abs(S[i * ld + k]) > std::abs(S[piv * ld + k])) piv = i;
    if (S[piv * ld + k] == 0.0) return false;
    if (piv != k) {
      for (int c = 0; c < r; ++c) std::swap(S[k * ld + c], S[piv * ld + c]);
      for (int c = 0; c < m; ++c) std::swap(rhs[k * m + c], rhs[piv * m + c]);
    }
    const double inv = 1.0 / S[k * ld + k];
    for (int i = k + 1; i < r; ++i) {
      const double f = S[i * ld + k] * inv;
      if (f == 0.0) continue;
      for (int c = k + 1; c < r; ++c) S[i * ld + c] -= f * S[k * ld + c];
      for (int c = 0; c < m; ++c) rhs[i * m + c] -= f * rhs[k * m + c];
    }
  }
  for (int k = r - 1; k >= 0; --k)
    for (int col = 0; col < m; ++col) {
      double s = rhs[k * m + col];
      for (int c = k + 1; c < r; ++c) s -= S[k * ld + c] * rhs[c * m + col];
      rhs[k * m + col] = s / S[k * ld + k];
    }
  return true;
}

}  // namespace

// The coupled step matrix at the current wheel places, solved exactly (engine/coupled_passage.hpp):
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

CoupledSolver::CoupledSolver(const StructureModel& s, const TrainModel& t, bool naive_reference)
    : s_(s), t_(t), naive_(naive_reference) {
  const int nw = static_cast<int>(t.wheels().size());
  places_.resize(nw);
  on_.reserve(nw);
  wheel_terms_.resize(nw);
  small_.resize(static_cast<std::size_t>(nw) * nw);
  phi_r_.resize(static_cast<std::size_t>(nw) * nw);
  small_rhs_.resize(static_cast<std::size_t>(nw) * LdltFactor::max_block);
  r_dot_x0_.resize(static_cast<std::size_t>(nw) * LdltFactor::max_block);
  blocks_.assign(static_cast<std::size_t>(nw) * nw * 16, 0.0);
  block_stamp_.assign(static_cast<std::size_t>(nw) * nw, -1);
  path_element_.assign(nw, -1);
  partners_.resize(nw);
  position_in_on_.assign(nw, -1);
  const int ns = s.n_dofs(), nv = t.n_dofs();
  z_.resize(static_cast<std::size_t>(ns) * LdltFactor::max_block);
  for (auto* v : {&vb_, &vz_, &vy_}) v->assign(static_cast<std::size_t>(nv) * LdltFactor::max_block, 0.0);
}

void CoupledSolver::set_coefficients(double a0, double a1, double inertia) {
  a0_ = a0;
  a1_ = a1;
  inertia_ = inertia;
  A0_ = s_.stiffness() + a0 * s_.mass() + a1 * s_.damping();
  A0_.makeCompressed();
  Avv_ = t_.stiffness() + a0 * t_.mass() + a1 * t_.damping();
  Avv_.makeCompressed();
  if (naive_) return;
  system_ = NewmarkSystem(A0_, s_.mass(), s_.damping(), FillOrdering::metis, "interaction: the track-bridge step matrix");
  vehicle_ = LdltFactor(Avv_, FillOrdering::amd, "interaction: the vehicles' step matrix");
  // G = Tᵀ A_VV⁻¹ T, one vehicle solve per wheel; exactly zero between wheels of uncoupled vehicles.
  const auto& wheels = t_.wheels();
  const int nw = static_cast<int>(wheels.size()), nv = t_.n_dofs();
  G_.setZero(nw, nw);
  Eigen::VectorXd e(nv), col(nv);
  for (int j = 0; j < nw; ++j) {
    e.setZero();
    add_attachment(wheels[j].attachment, 1.0, e.data(), 1);
    vehicle_.solve(e, col);
    for (int l = 0; l < nw; ++l) G_(l, j) = point_value(wheels[l].attachment, col);
  }
  for (int j = 0; j < nw; ++j) {
    partners_[j].clear();
    for (int l = 0; l < nw; ++l)
      if (G_(j, l) != 0.0) partners_[j].push_back(l);
  }
  depth_cap_ = system_.factor().max_depth() + 1;
  path_node_.assign(static_cast<std::size_t>(nw) * 4 * depth_cap_, -1);
  path_y_.assign(path_node_.size(), 0.0);
  path_yd_.assign(path_node_.size(), 0.0);
  path_depth_.assign(static_cast<std::size_t>(nw) * 4, -1);
  std::fill(path_element_.begin(), path_element_.end(), -1);
  std::fill(block_stamp_.begin(), block_stamp_.end(), -1);
}

void CoupledSolver::place_wheels(double x_lead, const IrregularityProfile& profile) {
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

void CoupledSolver::solve(double v, const Eigen::VectorXd& b_s, const Eigen::VectorXd& b_v, Eigen::VectorXd& x_s,
                          Eigen::VectorXd& x_v) {
  if (naive_) {
    compute_terms(v);
    return solve_rebuilding(b_s, b_v, x_s, x_v);
  }
  f_static_ = b_s;
  x_s.resize(s_.n_dofs());
  const Eigen::VectorXd* bv = &b_v;
  Eigen::VectorXd* xv = &x_v;
  Block b;
  b.F = f_static_.data();
  b.X = x_s.data();
  b.b_v = &bv;
  b.x_v = &xv;
  solve_block(v, b, nullptr);
}

void CoupledSolver::step_block(double v, const NewmarkRecurrence& rec, const Block& b) {
  if (!naive_) return solve_block(v, b, &rec);
  if (b.k != 1) throw std::logic_error("interaction: the reference solver runs one case at a time");
  const int ns = s_.n_dofs();
  const Eigen::Map<const Eigen::VectorXd> f(b.F, ns), w1(b.W1, ns), w2(b.W2, ns);
  compute_terms(v);
  Eigen::VectorXd b_s = f + s_.mass() * w1 + s_.damping() * w2, x_s;
  solve_rebuilding(b_s, *b.b_v[0], x_s, *b.x_v[0]);
  double worst = 0.0;
  for (int p = 0; p < ns; ++p) {
    NewmarkSystem::update(rec, b.U, b.W1, b.W2, p, x_s[p]);
    const double m = std::abs(x_s[p]);
    worst = (m > worst || m != m) ? m : worst;
  }
  b.max_abs_u[0] = worst;
}

void CoupledSolver::solve_block(double v, const Block& blk, const NewmarkRecurrence* rec) {
  const int k = blk.k;
  if (k < 1 || k > LdltFactor::max_block) throw std::logic_error("interaction: block of " + std::to_string(k) + " cases");
  compute_terms(v);
  const int r = static_cast<int>(on_.size()), ns = s_.n_dofs();
  auto active = [&](int c) { return !blk.active || blk.active[c]; };
  // Condense the vehicles, the k columns in one solve: y = A_VV⁻¹ b_v; b = b_s + Σ α_a N_a (T_aᵀ y).
  const int nv = t_.n_dofs();
  for (int c = 0; c < k; ++c)
    for (int i = 0; i < nv; ++i) vb_[static_cast<std::size_t>(i) * k + c] = active(c) ? (*blk.b_v[c])[i] : 0.0;
  vehicle_.forward_block(k, vb_.data(), vz_.data());
  vehicle_.backward_block(k, vz_.data(), vy_.data());
  for (int c = 0; c < k; ++c) {
    if (!active(c)) continue;
    const NewmarkStateView::Strided y{vy_.data() + c, k};
    for (int j : on_) {
      const WheelPlace& p = places_[j];
      const double fj = wheel_terms_[j].alpha * point_value(t_.wheels()[j].attachment, y);
      for (int i = 0; i < 4; ++i)
        if (p.dof[i] >= 0) blk.F[static_cast<std::size_t>(p.dof[i]) * k + c] += p.N[i] * fj;
    }
  }
  // One solve with the constant factor, split: z = L⁻¹ P b; the entries of x₀ = A₀⁻¹ b under the wheels
  // from z along their paths; the Woodbury correction −A₀⁻¹ U t enters z along the same paths (L⁻¹ P U
  // lives on them); then the backward half.
  double* z = z_.data();
  if (!rec && zero_s_.size() != ns) zero_s_.setZero(ns);
  system_.forward(k, blk.F, rec ? blk.W1 : zero_s_.data(), rec ? blk.W2 : zero_s_.data(), z);
  if (r > 0) woodbury(z, k);
  if (rec) system_.backward_update(k, z, *rec, blk.U, blk.W1, blk.W2, blk.max_abs_u);
  else system_.backward(k, z, blk.X);
  // Back-substitute the vehicles, again in one solve: x_v = A_VV⁻¹ (b_v + Σ_a T_a (R_a·x_s)).
  for (int c = 0; c < k; ++c) {
    if (!active(c)) continue;
    const NewmarkStateView::Strided xs{(rec ? blk.U : blk.X) + c, k};
    for (int j : on_) add_attachment(t_.wheels()[j].attachment, dot4(wheel_terms_[j].R, places_[j].dof, xs), vb_.data() + c, k);
  }
  vehicle_.forward_block(k, vb_.data(), vz_.data());
  vehicle_.backward_block(k, vz_.data(), vy_.data());
  for (int c = 0; c < k; ++c) {
    if (!active(c)) continue;
    Eigen::VectorXd& x = *blk.x_v[c];
    x.resize(nv);
    for (int i = 0; i < nv; ++i) x[i] = vy_[static_cast<std::size_t>(i) * k + c];
  }
}

void CoupledSolver::woodbury(double* z, int k) {
  const int r = static_cast<int>(on_.size());
  for (int j : on_) update_paths(j);
  for (int a = 0; a < r; ++a) {
    const int ja = on_[a];
    const WheelTerms& wa = wheel_terms_[ja];
    // x₀ under wheel a: path sums (LdltFactor::path_sum) of each column, the columns innermost.
    double x0[4][LdltFactor::max_block];
    for (int i = 0; i < 4; ++i) {
      const int dp = path_depth_[4 * ja + i];
      const std::size_t at = (static_cast<std::size_t>(ja) * 4 + i) * depth_cap_;
      for (int c = 0; c < k; ++c) x0[i][c] = 0.0;
      for (int d = 0; d <= dp; ++d) {
        const double yd = path_yd_[at + d];
        const double* zc = z + static_cast<std::size_t>(path_node_[at + d]) * k;
        for (int c = 0; c < k; ++c) x0[i][c] += yd * zc[c];
      }
    }
    for (int c = 0; c < k; ++c) {
      r_dot_x0_[a * k + c] = wa.R[0] * x0[0][c] + wa.R[1] * x0[1][c] + wa.R[2] * x0[2][c] + wa.R[3] * x0[3][c];
      small_rhs_[a * k + c] = wa.q[0] * x0[0][c] + wa.q[1] * x0[1][c] + wa.q[2] * x0[2][c] + wa.q[3] * x0[3][c];
    }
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
      for (int col = 0; col < k; ++col) small_rhs_[a * k + col] -= alpha * g * r_dot_x0_[c * k + col];
    }
  }
  for (int a = 0; a < r; ++a) position_in_on_[on_[a]] = -1;
  if (!solve_small_in_place(small_.data(), r, r, small_rhs_.data(), k))
    throw std::runtime_error("interaction: the coupled step matrix is singular");
  // z ← z − L⁻¹ P (Σ_b N_b t_b).
  for (int b = 0; b < r; ++b) {
    const int jb = on_[b];
    const WheelPlace& p = places_[jb];
    for (int i = 0; i < 4; ++i) {
      const int dp = path_depth_[4 * jb + i];
      if (dp < 0) continue;
      const std::size_t at = (static_cast<std::size_t>(jb) * 4 + i) * depth_cap_;
      double f[LdltFactor::max_block];
      for (int c = 0; c < k; ++c) f[c] = p.N[i] * small_rhs_[b * k + c];
      for (int d = 0; d <= dp; ++d) {
        const double y = path_y_[at + d];
        double* zc = z + static_cast<std::size_t>(path_node_[at + d]) * k;
        for (int c = 0; c < k; ++c) zc[c] -= f[c] * y;
      }
    }
  }
}

CoupledSolver::WheelTerms CoupledSolver::terms_of(int j, double v) const {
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

void CoupledSolver::add_attachment(const VehiclePoint& p, double value, double* x, int stride) {
  for (int i = 0; i < 2; ++i)
    if (p.dof[i] >= 0) x[static_cast<std::ptrdiff_t>(p.dof[i]) * stride] += p.weight[i] * value;
}

void CoupledSolver::update_paths(int j) {
  const WheelPlace& p = places_[j];
  if (path_element_[j] == p.element) return;
  path_element_[j] = p.element;
  for (int i = 0; i < 4; ++i) {
    const std::size_t at = (static_cast<std::size_t>(j) * 4 + i) * depth_cap_;
    path_depth_[4 * j + i] =
        p.dof[i] < 0 ? -1 : system_.factor().inverse_path(p.dof[i], &path_node_[at], &path_y_[at], &path_yd_[at]);
  }
}

const double* CoupledSolver::block(int ja, int jb) {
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
    block_stamp_[mirror] = static_cast<long>(places_[jb].element) * (s_.running_beam().n_elements() + 1) + places_[ja].element;
  }
  return B;
}

void CoupledSolver::solve_rebuilding(const Eigen::VectorXd& b_s, const Eigen::VectorXd& b_v, Eigen::VectorXd& x_s,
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

void CoupledSolver::compute_terms(double v) {
  on_.clear();
  for (std::size_t j = 0; j < places_.size(); ++j)
    if (places_[j].on_beam) on_.push_back(static_cast<int>(j));
  for (int j : on_) wheel_terms_[j] = terms_of(j, v);
}

SparseMatrix CoupledSolver::assemble_whole() const {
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

}  // namespace viaduct::detail
