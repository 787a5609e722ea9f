#include "eurocode/modal_solver.hpp"

#include "eurocode/speed_range.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "engine/model_checks.hpp"
#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/sparse_ldlt.hpp"
#include "eurocode/trains.hpp"

namespace viaduct::eurocode {
namespace {

// Exact response over one step Δt of q̈ + 2ζω q̇ + ω² q = f₀ + (f₁ − f₀)·τ/Δt from (q₀, v₀), 0 <= ζ < 1.
// Particular solution a + bτ with b = s/ω², a = f₀/ω² − 2ζ s/ω³ (s the force slope); the homogeneous part
// e^{−ζωτ}(c₁ cos ω_d τ + c₂ sin ω_d τ) matches the initial state.
void oscillator_step(double w, double z, double dt, double q0, double v0, double f0, double f1, double& q, double& v) {
  const double wd = w * std::sqrt(1.0 - z * z);
  const double s = (f1 - f0) / dt;
  const double b = s / (w * w);
  const double a = f0 / (w * w) - 2.0 * z * s / (w * w * w);
  const double c1 = q0 - a;
  const double c2 = (v0 + z * w * c1 - b) / wd;
  const double E = std::exp(-z * w * dt), C = std::cos(wd * dt), S = std::sin(wd * dt);
  q = E * (c1 * C + c2 * S) + a + b * dt;
  v = E * ((-z * w * c1 + wd * c2) * C + (-z * w * c2 - wd * c1) * S) + b;
}

// Nigam–Jennings recurrence: [q, q̇]ₙ₊₁ = A [q, q̇]ₙ + B [fₙ, fₙ₊₁], coefficients from the exact step
// applied to unit inputs (the step is linear in (q₀, v₀, f₀, f₁)).
struct Recurrence {
  double a11, a12, b11, b12;  // q
  double a21, a22, b21, b22;  // q̇
  double two_zw, w2;          // for q̈ = f − 2ζω q̇ − ω² q
};
Recurrence make_recurrence(double w, double z, double dt) {
  Recurrence r{};
  oscillator_step(w, z, dt, 1, 0, 0, 0, r.a11, r.a21);
  oscillator_step(w, z, dt, 0, 1, 0, 0, r.a12, r.a22);
  oscillator_step(w, z, dt, 0, 0, 1, 0, r.b11, r.b21);
  oscillator_step(w, z, dt, 0, 0, 0, 1, r.b12, r.b22);
  r.two_zw = 2 * z * w;
  r.w2 = w * w;
  return r;
}

// Linear functionals on the DOF vector of the bare bridge: displacement and bending moment at x. On a deck
// with torsion (issue 40) the displacement is read under the loaded track, w + e·φ (SectionRecorder's).
Eigen::VectorXd displacement_functional(const BeamMesh& beam, int n_dofs, double x) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n_dofs);
  const DofCombination c = beam_field_at(beam, x, BeamField::displacement);
  for (int i = 0; i < 4; ++i)
    if (c.dof[i] >= 0) e[c.dof[i]] += c.weight[i];
  const TwistCombination t = twist_at(beam, x, beam.eccentricity_m);  // no terms on a planar deck
  for (int i = 0; i < 2; ++i)
    if (t.dof[i] >= 0) e[t.dof[i]] += t.weight[i];
  return e;
}

// The deck's twist φ at x (issue 40): the unit-eccentricity part of a line's w + y·φ.
Eigen::VectorXd twist_functional(const BeamMesh& beam, int n_dofs, double x) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n_dofs);
  const TwistCombination t = twist_at(beam, x, 1.0);
  for (int i = 0; i < 2; ++i)
    if (t.dof[i] >= 0) e[t.dof[i]] += t.weight[i];
  return e;
}

// M = EI·w''; at an interior node the mean of both adjacent elements (as StructureModel::bridge_moment).
Eigen::VectorXd moment_functional(const BeamMesh& beam, int n_dofs, double x) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(n_dofs);
  auto add = [&](int e, double xi, double weight) {
    const double h = beam.node_x[e + 1] - beam.node_x[e];
    const HermiteShape s = hermite_shape(xi, h);
    const auto dofs = beam.element_dofs(e);
    for (int i = 0; i < 4; ++i)
      if (dofs[i] >= 0) m[dofs[i]] += weight * beam.EI[e] * s.ddN[i];
  };
  const double tol = 1e-9 * std::max(1.0, beam.x_end() - beam.x_begin());
  const int node = beam.node_at(x, tol);
  if (node > 0 && node < beam.n_nodes() - 1) {
    add(node - 1, 1.0, 0.5);
    add(node, 0.0, 0.5);
  } else {
    double xi = 0.0;
    const int e = beam.element_at(x, &xi);
    add(e, xi, 1.0);
  }
  return m;
}

// Field table for fast evaluation at a load point: for element e, nodal unknown i (w₁, θ₁, w₂, θ₂) and
// column c (a mode shape or an influence line) the nodal value of the field.
struct FieldTable {
  int n_cols = 0;
  std::vector<double> node_x;
  std::vector<double> coef;  // [(e·4 + i)·n_cols + c]: columns contiguous for the inner loop
  // A deck with torsion (issue 40): a load stands on the loaded track's line at e, so it also meets the
  // twist, e·φ linear in the element: [(e·2 + i)·n_cols + c] = e·(nodal φ of column c). Empty: planar.
  std::vector<double> twist_coef;

  bool uniform = false;  // equal elements: the element index is found by division, not search
  double h_uniform = 0.0;
  std::vector<char> joint;  // a viaduct's joint elements (BeamMesh::joint): a load there is shared linearly
  // A shear column's step (issue 39 item 3): a load on `element` left of xi adds −P (load · 1) to column col.
  struct Step {
    int col, element;
    double xi;
  };
  std::vector<Step> steps;

  void build(const BeamMesh& beam, const std::vector<const Eigen::VectorXd*>& fields) {
    n_cols = static_cast<int>(fields.size());
    node_x = beam.node_x;
    joint = beam.joint;
    const int ne = beam.n_elements();
    h_uniform = (node_x.back() - node_x.front()) / ne;
    uniform = true;
    for (int e = 0; e < ne; ++e)
      if (std::abs(node_x[e] - (node_x.front() + e * h_uniform)) > 1e-9 * h_uniform) uniform = false;
    coef.assign(static_cast<std::size_t>(beam.n_elements()) * n_cols * 4, 0.0);
    for (int e = 0; e < beam.n_elements(); ++e) {
      const auto dofs = beam.element_dofs(e);
      for (int c = 0; c < n_cols; ++c)
        for (int i = 0; i < 4; ++i)
          coef[(static_cast<std::size_t>(e) * 4 + i) * n_cols + c] = dofs[i] >= 0 ? (*fields[c])[dofs[i]] : 0.0;
    }
    twist_coef.clear();
    if (!beam.has_twist()) return;
    twist_coef.assign(static_cast<std::size_t>(ne) * n_cols * 2, 0.0);
    for (int e = 0; e < ne; ++e)
      for (int i = 0; i < 2; ++i) {
        const int dof = beam.twist_dof[static_cast<std::size_t>(e + i)];
        if (dof < 0) continue;  // a fork support
        for (int c = 0; c < n_cols; ++c)
          twist_coef[(static_cast<std::size_t>(e) * 2 + i) * n_cols + c] = beam.eccentricity_m * (*fields[c])[dof];
      }
  }
  // Where a load at x stands: its element and the element's shape functions there.
  struct Shape {
    int e;
    double xi, N0, N1, N2, N3;
  };
  Shape shape(double x) const {
    int e;
    if (uniform) {
      e = static_cast<int>((x - node_x.front()) / h_uniform);
    } else {
      const auto it = std::upper_bound(node_x.begin(), node_x.end(), x);
      e = static_cast<int>(it - node_x.begin()) - 1;
    }
    e = std::clamp(e, 0, static_cast<int>(node_x.size()) - 2);
    const double h = node_x[e + 1] - node_x[e];
    const double xi = (x - node_x[e]) / h, xi2 = xi * xi, xi3 = xi2 * xi;
    if (!joint.empty() && joint[static_cast<std::size_t>(e)]) return {e, xi, 1 - xi, 0.0, xi, 0.0};  // over a joint gap
    return {e, xi, 1 - 3 * xi2 + 2 * xi3, h * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3, h * (xi3 - xi2)};
  }
  // out[c] += load · field_c(x), x within the beam.
  void accumulate(double x, double load, double* out) const { accumulate(shape(x), load, out); }
  void accumulate(const Shape& sh, double load, double* out) const {
    const int e = sh.e;
    const double* k0 = &coef[static_cast<std::size_t>(e) * n_cols * 4];
    const double *k1 = k0 + n_cols, *k2 = k1 + n_cols, *k3 = k2 + n_cols;
    const double a0 = load * sh.N0, a1 = load * sh.N1, a2 = load * sh.N2, a3 = load * sh.N3;
    for (int c = 0; c < n_cols; ++c) out[c] += a0 * k0[c] + a1 * k1[c] + a2 * k2[c] + a3 * k3[c];
    if (!twist_coef.empty()) {  // the torque P·e (issue 40), φ linear in the element
      const double* t0 = &twist_coef[static_cast<std::size_t>(e) * n_cols * 2];
      const double* t1 = t0 + n_cols;
      const double b0 = load * (1 - sh.xi), b1 = load * sh.xi;
      for (int c = 0; c < n_cols; ++c) out[c] += b0 * t0[c] + b1 * t1[c];
    }
    for (const Step& s : steps)
      if (s.element == e && sh.xi < s.xi) out[s.col] += load;
  }
  // A probe's own load share (DeckForceProbe::loads) on column col: the influence line is K⁻¹ℓ less it.
  void add_load_terms(const DeckForceProbe& p, int col) {
    for (const DeckForceProbe::LoadTerm& t : p.loads) {
      coef[(static_cast<std::size_t>(t.element) * 4 + t.node) * n_cols + col] -= 1.0;
      if (t.step_xi > 0) steps.push_back({col, t.element, t.step_xi});
    }
  }
};

struct LoadPoint {
  double offset_m;
  double load_N;  // downward magnitude
};

std::vector<LoadPoint> load_points(const std::vector<Axle>& axles, LoadDistribution dist, double a) {
  if (axles.empty()) throw std::invalid_argument("modal passage: at least one axle is needed");
  // The C++ API's bound on a train (the parsers refuse more at the axles' pointer): engine/model_checks.hpp.
  if (axles.size() > max_train_axles)
    throw std::invalid_argument("modal passage: found " + std::to_string(axles.size()) + " axles, expected at most " +
                                std::to_string(max_train_axles));
  std::vector<LoadPoint> p;
  for (const Axle& ax : axles) {
    if (!(ax.offset_m >= 0) || !(ax.load_N > 0))
      throw std::invalid_argument("modal passage: axle offsets must be >= 0 and loads > 0");
    if (dist == LoadDistribution::point_axles) {
      p.push_back({ax.offset_m, ax.load_N});
    } else {
      // EN 1991-2 6.3.6.1 Figure 6.4 [M]: Q/4, Q/2, Q/4 at three consecutive sleepers.
      p.push_back({ax.offset_m - a, 0.25 * ax.load_N});
      p.push_back({ax.offset_m, 0.5 * ax.load_N});
      p.push_back({ax.offset_m + a, 0.25 * ax.load_N});
    }
  }
  std::stable_sort(p.begin(), p.end(), [](const LoadPoint& l, const LoadPoint& r) { return l.offset_m < r.offset_m; });
  return p;
}

// What a run needs beyond the basis: field tables and section coefficients.
struct Prepared {
  FieldTable table;  // columns: modes, then (if with_static) w-influence and M-influence per section
  int n_modes = 0, n_sections = 0;
  bool with_static = false;
  Eigen::MatrixXd phi_w;  // [section][mode]
  Eigen::MatrixXd phi_m;
  // ModalRunOptions::lines_m (issue 40): each section's twist φ per mode, and the lines' y − e.
  Eigen::MatrixXd phi_t;
  std::vector<double> line_offsets;
  // Issue 39 item 3 (with_static only): each section's shear on its left and right, each support's
  // reaction: their columns in the table (static influence lines) and their modal coefficients
  // V_k = ℓ_uᵀφ_k − ω_k² ℓ_aᵀφ_k (DeckForceProbe's stiffness and inertia forms; the damping force taken as
  // the modal 2ζω M φ q̇, so that ℓ_aᵀ(ü + damping) = Σ ℓ_aᵀφ_k (f_k − ω_k² q_k)).
  std::vector<int> col_vl, col_vr, col_r;
  Eigen::MatrixXd phi_vl, phi_vr, phi_r;
  std::vector<double> support_x;
};

// A probe's stiffness (u) and inertia (a) forms as vectors on the DOFs.
std::pair<Eigen::VectorXd, Eigen::VectorXd> probe_forms(const DeckForceProbe& p, int n) {
  Eigen::VectorXd lu = Eigen::VectorXd::Zero(n), la = Eigen::VectorXd::Zero(n);
  for (const DeckForceProbe::Term& t : p.terms) lu[t.dof] += t.u, la[t.dof] += t.a;
  return {lu, la};
}

Prepared prepare(const ModalBasis& basis, const std::vector<double>& sections, bool with_static, bool shear = false,
                 bool reactions = false, bool one_side = false, const std::vector<double>& lines = {}) {
  if ((shear || reactions) && !with_static)
    throw std::invalid_argument("modal passage: shear and reactions need the static correction (static_correction)");
  if (!basis.model) throw std::invalid_argument("modal basis without a model");
  if (sections.empty()) throw std::invalid_argument("modal passage: at least one section is needed");
  const BeamMesh& beam = basis.beam;
  const double L0 = beam.x_begin(), L1 = beam.x_end();
  const int n = basis.model->n_dofs();
  Prepared p;
  p.n_modes = basis.n_modes();
  p.n_sections = static_cast<int>(sections.size());
  p.with_static = with_static;
  p.phi_w.resize(p.n_sections, p.n_modes);
  p.phi_m.resize(p.n_sections, p.n_modes);
  if (!lines.empty()) {
    if (!beam.has_twist()) throw std::invalid_argument("modal passage: lines across the deck need a deck with torsion (GJ_Nm2)");
    p.phi_t.resize(p.n_sections, p.n_modes);
    for (double y : lines) {
      if (!std::isfinite(y)) throw std::invalid_argument("modal passage: a line across the deck must be finite");
      p.line_offsets.push_back(y - beam.eccentricity_m);
    }
  }
  std::vector<Eigen::VectorXd> infl;
  for (int s = 0; s < p.n_sections; ++s) {
    const double x = sections[s];
    if (!(x >= L0 - 1e-9 && x <= L1 + 1e-9))
      throw std::invalid_argument("modal passage: section x = " + std::to_string(x) + " m is not on the bridge");
    const double xc = std::clamp(x, L0, L1);
    const Eigen::VectorXd e = displacement_functional(beam, n, xc);
    const Eigen::VectorXd m = moment_functional(beam, n, xc);
    p.phi_w.row(s) = (basis.shapes.transpose() * e).transpose();
    p.phi_m.row(s) = (basis.shapes.transpose() * m).transpose();
    if (!lines.empty()) p.phi_t.row(s) = (basis.shapes.transpose() * twist_functional(beam, n, xc)).transpose();
    if (with_static) {
      // Maxwell–Betti: the response functional ℓᵀu to a unit load at x is (K⁻¹ℓ)(x).
      infl.push_back(static_displacement(*basis.model, e));
      infl.push_back(static_displacement(*basis.model, m));
    }
  }
  std::vector<Eigen::VectorXd> modes(p.n_modes);
  std::vector<const Eigen::VectorXd*> cols;
  for (int k = 0; k < p.n_modes; ++k) {
    modes[k] = basis.shapes.col(k);
    cols.push_back(&modes[k]);
  }
  for (const auto& g : infl) cols.push_back(&g);
  // Issue 39 item 3: the probes after the w and M columns, each its static influence line K⁻¹ℓ_u.
  std::vector<DeckForceProbe> probes;
  // The hot loop's economy (one_side): away from a support V(x⁻) and V(x⁺) differ only while a load stands
  // exactly at x, and either side's extreme is the other's a step later (within P·v·dt/L): one column, V(x⁺).
  // Over a support both (they differ by its reaction); the static references always both.
  auto over_support = [&](double x) {
    for (const BridgeSupport& b : basis.model->supports())
      if (std::abs(b.x_m - x) <= 1e-9 * std::max(1.0, L1)) return true;
    return false;
  };
  if (shear)
    for (int s = 0; s < p.n_sections; ++s) {
      const double xc = std::clamp(sections[s], L0, L1);
      const bool both = !one_side || over_support(xc);
      p.col_vl.push_back(both ? static_cast<int>(cols.size() + probes.size()) : -1);
      if (both) probes.push_back(basis.model->shear_probe(xc, true));
      p.col_vr.push_back(static_cast<int>(cols.size() + probes.size()));
      probes.push_back(basis.model->shear_probe(xc, false));
    }
  if (reactions)
    for (int k = 0; k < static_cast<int>(basis.model->supports().size()); ++k) {
      p.col_r.push_back(static_cast<int>(cols.size() + probes.size()));
      probes.push_back(basis.model->reaction_probe(k));
      p.support_x.push_back(basis.model->supports()[static_cast<std::size_t>(k)].x_m);
    }
  std::vector<Eigen::VectorXd> probe_infl;
  Eigen::MatrixXd coefs(static_cast<Eigen::Index>(probes.size()), p.n_modes);
  std::optional<LdltFactor> stiffness;  // one factor for every probe's influence line
  if (!probes.empty()) stiffness.emplace(basis.model->stiffness(), FillOrdering::amd, "modal passage: K");
  for (std::size_t j = 0; j < probes.size(); ++j) {
    const auto [lu, la] = probe_forms(probes[j], n);
    probe_infl.emplace_back(n);
    stiffness->solve(lu, probe_infl.back());
    for (int k = 0; k < p.n_modes; ++k) {
      const double w = basis.omega_rad_s[static_cast<std::size_t>(k)];
      coefs(static_cast<Eigen::Index>(j), k) = lu.dot(basis.shapes.col(k)) - w * w * la.dot(basis.shapes.col(k));
    }
  }
  for (const auto& g : probe_infl) cols.push_back(&g);
  p.table.build(beam, cols);
  for (std::size_t j = 0; j < probes.size(); ++j)
    p.table.add_load_terms(probes[j], static_cast<int>(cols.size() - probes.size() + j));
  p.phi_vl.resize(static_cast<Eigen::Index>(p.col_vl.size()), p.n_modes);
  p.phi_vr.resize(p.phi_vl.rows(), p.n_modes);
  p.phi_r.resize(static_cast<Eigen::Index>(p.col_r.size()), p.n_modes);
  const int first = static_cast<int>(cols.size() - probes.size());
  for (std::size_t s = 0; s < p.col_vl.size(); ++s) {
    p.phi_vl.row(static_cast<Eigen::Index>(s)) =
        p.col_vl[s] >= 0 ? coefs.row(p.col_vl[s] - first) : coefs.row(p.col_vr[s] - first);
    p.phi_vr.row(static_cast<Eigen::Index>(s)) = coefs.row(p.col_vr[s] - first);
  }
  for (std::size_t k = 0; k < p.col_r.size(); ++k) p.phi_r.row(static_cast<Eigen::Index>(k)) = coefs.row(p.col_r[k] - first);
  return p;
}

// Σ over the load points on the bridge (leading axle at X) of −P·field(x): the modal forces and the
// static responses. `lo`/`hi` are the sliding window into the offset-sorted load points (X increases).
// The window's sums also as an AVX2 clone, chosen at load time on CPUs that have it (GCC's target_clones; 7 %
// of a modal campaign's passages, issue 41). AVX2 without FMA: each column takes the same multiplies and adds
// in the same order in either clone, so the same bits. Not under clang (the sanitizer build: an ifunc
// resolver runs before the sanitizers' runtime).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define VIADUCT_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VIADUCT_AVX2_CLONES
#endif

struct LoadWindow {
  std::size_t lo = 0, hi = 0;
  std::vector<FieldTable::Shape> shapes;  // scratch: the window's loads
  VIADUCT_AVX2_CLONES void gather(const std::vector<LoadPoint>& pts, const FieldTable& t, double X, double x0, double x1,
                                  double* out) {
    while (hi < pts.size() && X - pts[hi].offset_m >= x0) ++hi;
    while (lo < hi && X - pts[lo].offset_m > x1) ++lo;
    std::fill(out, out + t.n_cols, 0.0);
    // Every load's place first, then the sums in the loads' order (the same arithmetic as one load at a
    // time): the places' divisions are independent and overlap (issue 41: one at a time, each waited on
    // the last load's sums and two divisions, half the modal solver's time).
    shapes.resize(hi - lo);
    for (std::size_t j = lo; j < hi; ++j) shapes[j - lo] = t.shape(X - pts[j].offset_m);
    for (std::size_t j = lo; j < hi; ++j) t.accumulate(shapes[j - lo], -pts[j].load_N, out);
  }
};

// NM > 0: the basis's mode count known at compile time, so that the per-mode loops of each step unroll
// (issue 41: with a few modes their loop overhead was most of a step); 0: any count. The same arithmetic
// in the same order either way, so the same bits.
template <int NM>
ModalPassageResult run_prepared_n(const ModalBasis& basis, const Prepared& prep, const std::vector<LoadPoint>& pts, double v,
                                  const ModalRunOptions& o, const std::vector<double>& sections, bool keep_history) {
  if (!(v > 0)) throw std::invalid_argument("modal passage: speed must be > 0");
  const int nm = NM > 0 ? NM : prep.n_modes, ns = prep.n_sections;
  double dt = o.dt_s;
  if (dt <= 0) {
    if (!(o.steps_per_period > 0)) throw std::invalid_argument("modal passage: steps_per_period must be > 0");
    dt = 1.0 / (o.steps_per_period * basis.frequencies_hz.back());
  }
  const double x0 = basis.beam.x_begin(), x1 = basis.beam.x_end();
  const double last = pts.back().offset_m;
  const double crossing = (x1 - x0 + last) / v;
  const double steps_d = std::ceil((crossing + std::max(0.0, o.free_vibration_s)) / dt - 1e-9);
  if (!(steps_d >= 1 && steps_d <= 2.0e8))  // bounded before the cast (issue 18)
    throw std::invalid_argument("modal passage: " + std::to_string(steps_d) + " steps, expected 1 to 2e8 (speed too low?)");
  const int steps = static_cast<int>(steps_d);

  std::vector<Recurrence> rec(nm);
  for (int k = 0; k < nm; ++k) rec[k] = make_recurrence(basis.omega_rad_s[k], basis.damping_ratios[k], dt);

  ModalPassageResult r;
  r.speed_m_per_s = v;
  r.dt_s = dt;
  r.steps = steps;
  r.sections.resize(ns);
  for (int s = 0; s < ns; ++s) r.sections[s].x_m = sections[s];
  for (int s = 0; s < ns; ++s) r.sections[s].line_acceleration_ms2.assign(prep.line_offsets.size(), 0.0);
  for (double x : prep.support_x) r.supports.push_back({x, 0.0, 0.0});
  if (keep_history) {
    r.history.displacement_m.assign(ns, {});
    r.history.acceleration_ms2.assign(ns, {});
    r.history.moment_Nm.assign(ns, {});
  }

  const int nc = prep.table.n_cols;
  std::vector<double> f(nc), q(nm, 0.0), qd(nm, 0.0), qdd(nm), fprev(nm);
  LoadWindow win;
  // Section coefficients row-major [section][mode] for contiguous access.
  std::vector<double> cw(static_cast<std::size_t>(ns) * nm), cm(cw.size()), inv_w2(nm), qc(nm);
  for (int s = 0; s < ns; ++s)
    for (int k = 0; k < nm; ++k) cw[s * nm + k] = prep.phi_w(s, k), cm[s * nm + k] = prep.phi_m(s, k);
  for (int k = 0; k < nm; ++k) inv_w2[k] = 1.0 / rec[k].w2;
  const std::size_t nl = prep.line_offsets.size();
  std::vector<double> ct(nl ? cw.size() : 0);  // issue 40: the sections' twist coefficients, lines_m only
  for (int s = 0; nl && s < ns; ++s)
    for (int k = 0; k < nm; ++k) ct[s * nm + k] = prep.phi_t(s, k);
  // The shear and reaction coefficients row-major too (issue 39 item 3; empty when not asked).
  auto rows_of = [&](const Eigen::MatrixXd& phi) {
    std::vector<double> out(static_cast<std::size_t>(phi.rows()) * nm);
    for (Eigen::Index i = 0; i < phi.rows(); ++i)
      for (int k = 0; k < nm; ++k) out[static_cast<std::size_t>(i) * nm + k] = phi(i, k);
    return out;
  };
  const std::vector<double> cvl = rows_of(prep.phi_vl), cvr = rows_of(prep.phi_vr), cr = rows_of(prep.phi_r);
  auto record = [&](int step) {
    // Modal coordinates less their quasi-static part when the static correction supplies it exactly.
    for (int k = 0; k < nm; ++k) qc[k] = prep.with_static ? q[k] - f[k] * inv_w2[k] : q[k];
    for (int s = 0; s < ns; ++s) {
      double w = 0, a = 0, m = 0;
      const double *pw = &cw[s * nm], *pm = &cm[s * nm];
      for (int k = 0; k < nm; ++k) {
        w += pw[k] * qc[k];
        m += pm[k] * qc[k];
        a += pw[k] * qdd[k];
      }
      if (prep.with_static) {
        w += f[nm + 2 * s];
        m += f[nm + 2 * s + 1];
      }
      ModalSectionPeaks& e = r.sections[s];
      e.max_abs_displacement_m = std::max(e.max_abs_displacement_m, std::abs(w));
      e.min_displacement_m = std::min(e.min_displacement_m, w);
      e.max_abs_acceleration_ms2 = std::max(e.max_abs_acceleration_ms2, std::abs(a));
      e.max_abs_moment_Nm = std::max(e.max_abs_moment_Nm, std::abs(m));
      e.max_moment_Nm = std::max(e.max_moment_Nm, m);
      e.min_moment_Nm = std::min(e.min_moment_Nm, m);
      if (nl) {  // the other lines y (issue 40): (w + e·φ)¨ + (y − e)·φ̈
        double at = 0;
        const double* pt = &ct[s * nm];
        for (int k = 0; k < nm; ++k) at += pt[k] * qdd[k];
        for (std::size_t l = 0; l < nl; ++l)
          e.line_acceleration_ms2[l] = std::max(e.line_acceleration_ms2[l], std::abs(a + prep.line_offsets[l] * at));
      }
      if (keep_history) {
        r.history.displacement_m[s].push_back(w);
        r.history.acceleration_ms2[s].push_back(a);
        r.history.moment_Nm[s].push_back(m);
      }
    }
    // Issue 39 item 3: V and R as w and M, the static influence line plus the modal series of the rest.
    auto series = [&](const std::vector<double>& phi, std::size_t row, int col) {
      double x = f[static_cast<std::size_t>(col)];
      const double* pr = &phi[row * static_cast<std::size_t>(nm)];
      for (int k = 0; k < nm; ++k) x += pr[k] * qc[k];
      return x;
    };
    for (std::size_t s = 0; s < prep.col_vl.size(); ++s) {
      const double right = std::abs(series(cvr, s, prep.col_vr[s]));
      const double v = prep.col_vl[s] >= 0 ? std::max(std::abs(series(cvl, s, prep.col_vl[s])), right) : right;
      r.sections[s].max_abs_shear_N = std::max(r.sections[s].max_abs_shear_N, v);
    }
    for (std::size_t k = 0; k < prep.col_r.size(); ++k) {
      const double x = series(cr, k, prep.col_r[k]);
      r.supports[k].max_reaction_N = std::max(r.supports[k].max_reaction_N, x);
      r.supports[k].min_reaction_N = std::min(r.supports[k].min_reaction_N, x);
    }
    if (keep_history) r.history.t_s.push_back(step * dt);
  };

  win.gather(pts, prep.table, x0, x0, x1, f.data());
  for (int k = 0; k < nm; ++k) qdd[k] = f[k];  // at rest: q̈(0) = f(0)
  record(0);
  for (int step = 1; step <= steps; ++step) {
    for (int k = 0; k < nm; ++k) fprev[k] = f[k];
    win.gather(pts, prep.table, x0 + v * step * dt, x0, x1, f.data());
    for (int k = 0; k < nm; ++k) {
      const Recurrence& c = rec[k];
      const double qn = c.a11 * q[k] + c.a12 * qd[k] + c.b11 * fprev[k] + c.b12 * f[k];
      const double vn = c.a21 * q[k] + c.a22 * qd[k] + c.b21 * fprev[k] + c.b22 * f[k];
      q[k] = qn;
      qd[k] = vn;
      qdd[k] = f[k] - c.two_zw * vn - c.w2 * qn;
    }
    record(step);
  }
  return r;
}

ModalPassageResult run_prepared(const ModalBasis& basis, const Prepared& prep, const std::vector<LoadPoint>& pts, double v,
                                const ModalRunOptions& o, const std::vector<double>& sections, bool keep_history) {
  switch (prep.n_modes) {
    case 1: return run_prepared_n<1>(basis, prep, pts, v, o, sections, keep_history);
    case 2: return run_prepared_n<2>(basis, prep, pts, v, o, sections, keep_history);
    case 3: return run_prepared_n<3>(basis, prep, pts, v, o, sections, keep_history);
    case 4: return run_prepared_n<4>(basis, prep, pts, v, o, sections, keep_history);
    case 5: return run_prepared_n<5>(basis, prep, pts, v, o, sections, keep_history);
    case 6: return run_prepared_n<6>(basis, prep, pts, v, o, sections, keep_history);
    default: return run_prepared_n<0>(basis, prep, pts, v, o, sections, keep_history);
  }
}

}  // namespace

double acceleration_cutoff_hz(double n0_hz, double n3_hz) {
  return std::max({30.0, 1.5 * n0_hz, n3_hz});  // EN 1990 A2.4.4.2.1(4)P [M]
}

bool is_torsional_mode(const StructureModel& model, const Eigen::VectorXd& phi) {
  const SparseMatrix& twist = model.deck_twist_mass();
  if (twist.rows() == 0) return false;
  return phi.dot(twist * phi) > 0.5 * phi.dot(model.mass() * phi);
}

namespace {
// A deck with torsion (issue 40): its lowest modes, enough of them for the basis — n0 and n3 the bending
// modes' (EN 1990 A2.4.4.2.1(4)P speaks of the deck's bending; the torsional ones would crowd them out), the
// third torsional one found for the cut-off max(30 Hz, 1.5 n0, max(n3, n3,T)) (campaigns' en_acceleration_cutoff_hz),
// and every mode up to the cut-off (or the n_modes lowest) computed. Sets b.n0_hz, n3_hz, n3_torsion_hz.
ModalResult torsion_deck_modes(const StructureModel& model, const ModalBasisOptions& o, ModalBasis& b) {
  const int max_modes = model.n_dofs() - 1;
  int m = std::min(o.n_modes ? std::max(*o.n_modes, 8) : 8, max_modes);
  for (;;) {
    ModalResult modes = compute_modes(model.stiffness(), model.mass(), m);
    std::vector<double> bending, torsion;
    for (int k = 0; k < m; ++k)
      (is_torsional_mode(model, modes.shapes.col(k)) ? torsion : bending)
          .push_back(modes.frequencies_hz[static_cast<std::size_t>(k)]);
    const bool all = m == max_modes;
    if ((bending.size() >= 3 && torsion.size() >= 3) || all) {
      if (bending.empty()) throw std::invalid_argument("build_modal_basis: the deck has no bending mode");
      b.n0_hz = bending[0];
      b.n3_hz = bending[std::min<std::size_t>(2, bending.size() - 1)];
      b.n3_torsion_hz = torsion.size() >= 3 ? torsion[2] : 0.0;
      const double top = o.n_modes     ? 0.0
                         : o.cutoff_hz ? *o.cutoff_hz
                                       : acceleration_cutoff_hz(b.n0_hz, std::max(b.n3_hz, b.n3_torsion_hz));
      if (all || (o.n_modes ? m >= *o.n_modes : modes.frequencies_hz.back() > top)) return modes;
    }
    m = std::min(2 * m, max_modes);
  }
}
}  // namespace

ModalBasis build_modal_basis(const StructureModel& model, const ModalBasisOptions& o) {
  if (model.has_track()) throw std::invalid_argument("build_modal_basis: the modal solver works on the bare bridge (no track)");
  if (o.damping == ModalDamping::uniform && !(o.damping_ratio >= 0 && o.damping_ratio < 1))
    throw std::invalid_argument("build_modal_basis: damping_ratio must be in [0, 1)");
  const int n_dofs = model.n_dofs();
  const int max_modes = n_dofs - 1;
  if (max_modes < 1) throw std::invalid_argument("build_modal_basis: the model has too few DOFs");
  if (o.n_modes && (*o.n_modes < 1 || *o.n_modes > max_modes))
    throw std::invalid_argument("build_modal_basis: n_modes must be in [1, " + std::to_string(max_modes) + "]");
  if (o.cutoff_hz && !(*o.cutoff_hz > 0)) throw std::invalid_argument("build_modal_basis: cutoff_hz must be > 0");

  ModalBasis b;
  int m = 0, keep = 0;
  ModalResult modes;
  if (model.deck_twist_mass().rows() > 0) {
    modes = torsion_deck_modes(model, o, b);
    m = static_cast<int>(modes.frequencies_hz.size());
  } else {
    m = o.n_modes ? std::max(*o.n_modes, std::min(3, max_modes)) : std::min(8, max_modes);
    modes = compute_modes(model.stiffness(), model.mass(), m);
    b.n0_hz = modes.frequencies_hz[0];
    b.n3_hz = modes.frequencies_hz[std::min<std::size_t>(2, modes.frequencies_hz.size() - 1)];
  }
  if (o.n_modes) {
    keep = *o.n_modes;
  } else {
    b.cutoff_hz = o.cutoff_hz ? *o.cutoff_hz : acceleration_cutoff_hz(b.n0_hz, std::max(b.n3_hz, b.n3_torsion_hz));
    while (modes.frequencies_hz.back() <= b.cutoff_hz && m < max_modes) {
      m = std::min(2 * m, max_modes);
      modes = compute_modes(model.stiffness(), model.mass(), m);
    }
    while (keep < m && modes.frequencies_hz[keep] <= b.cutoff_hz * (1 + 1e-12)) ++keep;
    if (keep == 0) keep = 1;  // the first mode is always kept
  }
  b.frequencies_hz.assign(modes.frequencies_hz.begin(), modes.frequencies_hz.begin() + keep);
  b.shapes = modes.shapes.leftCols(keep);
  if (model.deck_twist_mass().rows() > 0)
    for (int k = 0; k < keep; ++k) b.torsional.push_back(is_torsional_mode(model, b.shapes.col(k)) ? 1 : 0);
  const RayleighFit& ray = model.rayleigh();
  for (double fhz : b.frequencies_hz) {
    const double w = 2 * M_PI * fhz;
    if (!(w > 0)) throw std::invalid_argument("build_modal_basis: a rigid-body mode (0 Hz): the bridge is not supported");
    b.omega_rad_s.push_back(w);
    const double z = o.damping == ModalDamping::uniform ? o.damping_ratio : ray.alpha_per_s / (2 * w) + ray.beta_s * w / 2;
    if (!(z >= 0 && z < 1))
      throw std::invalid_argument("build_modal_basis: modal damping ratio " + std::to_string(z) + " at " + std::to_string(fhz) +
                                  " Hz is not in [0, 1)");
    b.damping_ratios.push_back(z);
  }
  b.beam = model.bridge_beam();
  b.model = &model;
  return b;
}

ModalPassageResult run_modal_passage(const ModalBasis& basis, const std::vector<Axle>& axles, double v,
                                     const ModalRunOptions& o) {
  return ModalPassagePlan(basis, o).run(axles, v, o.keep_history);
}

ModalPassagePlan::ModalPassagePlan(const ModalBasis& basis, const ModalRunOptions& o)
    : basis_(basis),
      options_(o),
      tables_(std::make_shared<const Prepared>(
          prepare(basis, o.sections_m, o.static_correction, o.shear, o.reactions, true, o.lines_m))) {}

ModalPassagePlan::~ModalPassagePlan() = default;

ModalPassageResult ModalPassagePlan::run(const std::vector<Axle>& axles, double v, bool keep_history) const {
  const ModalRunOptions& o = options_;
  return run_prepared(basis_, *static_cast<const Prepared*>(tables_.get()),
                      load_points(axles, o.distribution, o.sleeper_spacing_m), v, o, o.sections_m, keep_history);
}

std::vector<StaticPeaks> static_train_peaks(const ModalBasis& basis, const std::vector<Axle>& axles,
                                            const std::vector<double>& sections, double step_m, LoadDistribution dist, double a) {
  if (!(step_m > 0)) throw std::invalid_argument("static_train_peaks: step must be > 0");
  const Prepared prep = prepare(basis, sections, true, true);
  const auto pts = load_points(axles, dist, a);
  const double x0 = basis.beam.x_begin(), x1 = basis.beam.x_end();
  const double end = x1 + pts.back().offset_m;
  std::vector<StaticPeaks> out(sections.size());
  for (std::size_t s = 0; s < sections.size(); ++s) out[s].x_m = sections[s];
  std::vector<double> f(prep.table.n_cols);
  LoadWindow win;
  const long n = static_cast<long>(std::ceil((end - x0) / step_m));
  for (long i = 0; i <= n; ++i) {
    win.gather(pts, prep.table, std::min(x0 + i * step_m, end), x0, x1, f.data());
    for (int s = 0; s < prep.n_sections; ++s) {
      out[s].max_abs_displacement_m = std::max(out[s].max_abs_displacement_m, std::abs(f[prep.n_modes + 2 * s]));
      out[s].max_abs_moment_Nm = std::max(out[s].max_abs_moment_Nm, std::abs(f[prep.n_modes + 2 * s + 1]));
      out[s].max_abs_shear_N =
          std::max({out[s].max_abs_shear_N, std::abs(f[static_cast<std::size_t>(prep.col_vl[static_cast<std::size_t>(s)])]),
                    std::abs(f[static_cast<std::size_t>(prep.col_vr[static_cast<std::size_t>(s)])])});
    }
  }
  return out;
}

std::vector<ModalSupportPeaks> static_train_reactions(const ModalBasis& basis, const std::vector<Axle>& axles, double step_m,
                                                      LoadDistribution dist, double a) {
  if (!(step_m > 0)) throw std::invalid_argument("static_train_reactions: step must be > 0");
  const double x0 = basis.beam.x_begin(), x1 = basis.beam.x_end();
  const Prepared prep = prepare(basis, {x0}, true, false, true);
  const auto pts = load_points(axles, dist, a);
  const double end = x1 + pts.back().offset_m;
  std::vector<ModalSupportPeaks> out;
  for (double x : prep.support_x) out.push_back({x, 0.0, 0.0});
  std::vector<double> f(prep.table.n_cols);
  LoadWindow win;
  const long n = static_cast<long>(std::ceil((end - x0) / step_m));
  for (long i = 0; i <= n; ++i) {
    win.gather(pts, prep.table, std::min(x0 + i * step_m, end), x0, x1, f.data());
    for (std::size_t k = 0; k < out.size(); ++k) {
      const double r = f[static_cast<std::size_t>(prep.col_r[k])];
      out[k].max_reaction_N = std::max(out[k].max_reaction_N, r);
      out[k].min_reaction_N = std::min(out[k].min_reaction_N, r);
    }
  }
  return out;
}

namespace {
// The largest effect of LM71 (EN 1991-2 6.3.2 Figure 6.2 [M]) on the response in column `col` of `table`
// (an influence line for a unit downward load): the four point forces at their worst position plus the
// uniform load on the adverse parts of the influence line outside the point-force zone, either sign.
double lm71_max_effect(const FieldTable& table, int col, double x0, double x1, double h) {
  // EN 1991-2 6.3.2 Figure 6.2 [M]; the 4 × 250 kN at 1.6 m group also appears in xcfem/xc
  // EC1_rail_load_models.py (locomotiveLM1); 80 kN/m and the 0.8 m clearance are from memory.
  constexpr double Q = 250e3, q = 80e3, pitch = 1.6, clear = 0.8;
  const int n = std::max(1, static_cast<int>(std::ceil((x1 - x0) / h)));
  const double dx = (x1 - x0) / n;
  std::vector<double> f(table.n_cols);
  auto unit_response = [&](double x) {
    std::fill(f.begin(), f.end(), 0.0);
    table.accumulate(x, -1.0, f.data());  // a unit downward load at x
    return f[col];
  };
  std::vector<double> il(n + 1);
  for (int i = 0; i <= n; ++i) il[i] = unit_response(x0 + i * dx);
  double best = 0.0;
  for (double sign : {1.0, -1.0}) {
    // Prefix integral (trapezoid) of the adverse part of sign·IL.
    std::vector<double> P(n + 1, 0.0);
    for (int i = 1; i <= n; ++i) P[i] = P[i - 1] + 0.5 * dx * (std::max(0.0, sign * il[i - 1]) + std::max(0.0, sign * il[i]));
    auto integral_to = [&](double x) {  // ∫ from x0 to x, linear within a cell
      const double u = std::clamp((x - x0) / dx, 0.0, static_cast<double>(n));
      const int i = std::min(static_cast<int>(u), n - 1);
      return P[i] + (u - i) * (P[i + 1] - P[i]);
    };
    const double a_begin = x0 - 3 * pitch - 2 * clear;
    const long n_pos = static_cast<long>(std::floor((x1 + clear - a_begin) / h + 1e-9));
    for (long ip = 0; ip <= n_pos; ++ip) {
      const double a = a_begin + ip * h;  // first point force
      double e = 0.0;
      for (int k = 0; k < 4; ++k) {
        const double x = a + k * pitch;
        if (x >= x0 && x <= x1) e += Q * sign * unit_response(x);
      }
      e += q * (P[n] - (integral_to(a + 3 * pitch + clear) - integral_to(a - clear)));
      best = std::max(best, e);
    }
  }
  return best;
}
}  // namespace

std::vector<StaticPeaks> lm71_static_peaks(const ModalBasis& basis, const std::vector<double>& sections, double alpha, double h) {
  if (!(alpha > 0) || !(h > 0)) throw std::invalid_argument("lm71_static_peaks: alpha and step must be > 0");
  const Prepared prep = prepare(basis, sections, true);
  const double x0 = basis.beam.x_begin(), x1 = basis.beam.x_end();
  std::vector<StaticPeaks> out(sections.size());
  for (int s = 0; s < prep.n_sections; ++s) {
    out[s].x_m = sections[s];
    out[s].max_abs_displacement_m = alpha * lm71_max_effect(prep.table, prep.n_modes + 2 * s, x0, x1, h);
    out[s].max_abs_moment_Nm = alpha * lm71_max_effect(prep.table, prep.n_modes + 2 * s + 1, x0, x1, h);
  }
  return out;
}

double lm71_static_rotation_rad(const ModalBasis& basis, double x_m, double alpha, double h) {
  if (!(alpha > 0) || !(h > 0)) throw std::invalid_argument("lm71_static_rotation_rad: alpha and step must be > 0");
  if (!basis.model) throw std::invalid_argument("modal basis without a model");
  const BeamMesh& beam = basis.beam;
  if (!(x_m >= beam.x_begin() - 1e-9 && x_m <= beam.x_end() + 1e-9))
    throw std::invalid_argument("lm71_static_rotation_rad: x is not on the bridge");
  const double x = std::clamp(x_m, beam.x_begin(), beam.x_end());
  Eigen::VectorXd slope = Eigen::VectorXd::Zero(basis.model->n_dofs());
  const DofCombination c = beam_field_at(beam, x, BeamField::slope);
  for (int i = 0; i < 4; ++i)
    if (c.dof[i] >= 0) slope[c.dof[i]] += c.weight[i];
  const Eigen::VectorXd g = static_displacement(*basis.model, slope);  // slope influence line (Maxwell–Betti)
  FieldTable table;
  table.build(beam, {&g});
  return alpha * lm71_max_effect(table, 0, beam.x_begin(), beam.x_end(), h);
}

std::vector<DeckEndEffects> lm71_deck_end_effects(const StructureModel& model, double alpha, double h) {
  if (!(alpha > 0) || !(h > 0)) throw std::invalid_argument("lm71_deck_end_effects: alpha and step must be > 0");
  const BeamMesh& deck = model.bridge_beam();
  const int n = model.n_dofs();
  // The unit combinations of the deck DOFs each effect reads; its influence line is K⁻¹ of it (Maxwell–Betti).
  auto unit = [&](std::initializer_list<std::pair<int, double>> terms) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    for (auto [dof, w] : terms)
      if (dof >= 0) e[dof] += w;
    return e;
  };
  const std::vector<DeckExtent>& decks = model.decks();
  std::vector<DeckEndEffects> out;
  std::vector<Eigen::VectorXd> lines;
  const DeckExtent &first = decks.front(), &last = decks.back();
  out.push_back({-1, first.x_begin_m});
  lines.push_back(unit({{deck.theta_dof[first.first_node], 1.0}}));
  lines.push_back(unit({{deck.w_dof[first.first_node], 1.0}}));
  for (std::size_t d = 0; d + 1 < decks.size(); ++d) {
    out.push_back({static_cast<int>(d), decks[d].x_end_m});
    const int a = decks[d].last_node, b = decks[d + 1].first_node;
    lines.push_back(unit({{deck.theta_dof[a], 1.0}, {deck.theta_dof[b], -1.0}}));  // θ₁ + θ₂
    lines.push_back(unit({{deck.w_dof[b], 1.0}, {deck.w_dof[a], -1.0}}));          // the step
  }
  out.push_back({static_cast<int>(decks.size()) - 1, last.x_end_m});
  out.back().abutment = true;
  out.front().abutment = true;
  lines.push_back(unit({{deck.theta_dof[last.last_node], 1.0}}));
  lines.push_back(unit({{deck.w_dof[last.last_node], 1.0}}));
  std::vector<Eigen::VectorXd> g;
  for (const Eigen::VectorXd& e : lines) g.push_back(static_displacement(model, e));
  std::vector<const Eigen::VectorXd*> cols;
  for (const Eigen::VectorXd& v : g) cols.push_back(&v);
  const BeamMesh& running = model.running_beam();  // the loads stand on the rail under a track
  FieldTable table;
  table.build(running, cols);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].rotation_rad = alpha * lm71_max_effect(table, static_cast<int>(2 * k), running.x_begin(), running.x_end(), h);
    out[k].displacement_m = alpha * lm71_max_effect(table, static_cast<int>(2 * k + 1), running.x_begin(), running.x_end(), h);
  }
  return out;
}

std::vector<double> deck_sections(const BridgeInput& bridge, int n_per_span) {
  if (n_per_span < 2) throw std::invalid_argument("deck_sections: n_per_span must be >= 2");
  std::vector<double> x;
  double start = 0.0;
  for (double L : bridge.spans_m) {
    for (int i = 1; i < n_per_span; ++i) x.push_back(start + L * i / n_per_span);
    start += L;
  }
  return x;
}

std::vector<EnvelopeTrain> hslm_a_envelope_trains() {
  std::vector<EnvelopeTrain> t;
  for (int i = 1; i <= 10; ++i) t.push_back({hslm_a_parameters(i).name, hslm_a_axles(i)});
  return t;
}

namespace {
void check_envelope_options(const EnvelopeOptions& o, const char* who) {
  if (o.trains.empty() || o.speeds_m_per_s.empty())
    throw std::invalid_argument(std::string(who) + ": at least one train and one speed are needed");
  for (double v : o.speeds_m_per_s)
    if (!(v > 0)) throw std::invalid_argument(std::string(who) + ": speeds must be > 0");
}
}  // namespace

EnvelopeResult run_modal_envelope(const ModalBasis& basis, const EnvelopeOptions& o) {
  const auto wall = std::chrono::steady_clock::now();
  check_envelope_options(o, "run_modal_envelope");
  const Prepared prep = prepare(basis, o.run.sections_m, o.run.static_correction);
  const int nt = static_cast<int>(o.trains.size()), nv = static_cast<int>(o.speeds_m_per_s.size());
  std::vector<std::vector<LoadPoint>> pts;
  for (const auto& t : o.trains) pts.push_back(load_points(t.axles, o.run.distribution, o.run.sleeper_spacing_m));
  const int n_cases = nt * nv;
  std::vector<std::vector<ModalSectionPeaks>> cases(static_cast<std::size_t>(n_cases));
  const int threads = o.n_threads > 0 ? o.n_threads : omp_get_max_threads();
  // Each case writes only its own slot: no shared accumulation, so the thread count cannot change results.
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int c = 0; c < n_cases; ++c) {
    const int t = c / nv, s = c % nv;
    cases[c] = run_prepared(basis, prep, pts[t], o.speeds_m_per_s[s], o.run, o.run.sections_m, false).sections;
  }
  EnvelopeResult r = envelope_of_cases(basis, o, std::move(cases));
  r.n_threads = threads;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  return r;
}

EnvelopeResult envelope_of_cases(const ModalBasis& basis, const EnvelopeOptions& o,
                                 std::vector<std::vector<ModalSectionPeaks>> cases, std::vector<char> present,
                                 std::vector<std::vector<ModalSupportPeaks>> support_cases) {
  check_envelope_options(o, "envelope_of_cases");
  const int nt = static_cast<int>(o.trains.size()), nv = static_cast<int>(o.speeds_m_per_s.size());
  const int ns = static_cast<int>(o.run.sections_m.size()), n_cases = nt * nv;
  if (static_cast<int>(cases.size()) != n_cases || (!present.empty() && static_cast<int>(present.size()) != n_cases))
    throw std::invalid_argument("envelope_of_cases: one entry per train and speed is needed");
  EnvelopeResult r;
  r.cases = std::move(cases);
  r.present = std::move(present);
  for (int c = 0; c < n_cases; ++c)
    if (r.has(c) && static_cast<int>(r.cases[c].size()) != ns)
      throw std::invalid_argument("envelope_of_cases: a case without one peak per section");
  r.support_cases = std::move(support_cases);
  for (const auto& t : o.trains) {
    if (!r.support_cases.empty())
      r.static_supports.push_back(
          static_train_reactions(basis, t.axles, o.static_step_m, o.run.distribution, o.run.sleeper_spacing_m));
    r.train_names.push_back(t.name);
    r.static_peaks.push_back(
        static_train_peaks(basis, t.axles, o.run.sections_m, o.static_step_m, o.run.distribution, o.run.sleeper_spacing_m));
  }
  r.speeds_m_per_s = o.speeds_m_per_s;
  r.n_threads = 1;
  // Reduction in case order; strict '>' keeps the first governing case on ties.
  r.sections.resize(ns);
  for (int k = 0; k < ns; ++k) {
    SectionEnvelope& e = r.sections[k];
    e.x_m = o.run.sections_m[k];
    for (int c = 0; c < n_cases; ++c) {
      if (!r.has(c)) continue;
      const int t = c / nv;
      const double v = o.speeds_m_per_s[c % nv];
      const ModalSectionPeaks& p = r.cases[c][k];
      const StaticPeaks& st = r.static_peaks[t][k];
      auto take = [&](EnvelopeValue& ev, double val) {
        if (ev.train < 0 || val > ev.value) ev = {val, t, v};
      };
      take(e.displacement_m, p.max_abs_displacement_m);
      take(e.acceleration_ms2, p.max_abs_acceleration_ms2);
      take(e.moment_Nm, p.max_abs_moment_Nm);
      // EN 1991-2 6.4.6.5(3) [M]: φ'dyn = max|y_dyn| / max|y_stat| − 1.
      if (st.max_abs_displacement_m > 0) take(e.phi_dyn_displacement, p.max_abs_displacement_m / st.max_abs_displacement_m - 1);
      if (st.max_abs_moment_Nm > 0) take(e.phi_dyn_moment, p.max_abs_moment_Nm / st.max_abs_moment_Nm - 1);
    }
  }
  return r;
}

nlohmann::json to_json(const EnvelopeResult& r) {
  auto value = [&](const EnvelopeValue& v) {
    nlohmann::json j = {{"value", v.value}, {"speed_m_per_s", v.speed_m_per_s}, {"speed_kmh", speed_kmh(v.speed_m_per_s)}};
    j["train"] = v.train >= 0 ? nlohmann::json(r.train_names[static_cast<std::size_t>(v.train)]) : nlohmann::json(nullptr);
    return j;
  };
  nlohmann::json sections = nlohmann::json::array();
  for (const SectionEnvelope& s : r.sections)
    sections.push_back({{"x_m", s.x_m},
                        {"max_abs_displacement_m", value(s.displacement_m)},
                        {"max_abs_acceleration_ms2", value(s.acceleration_ms2)},
                        {"max_abs_moment_Nm", value(s.moment_Nm)},
                        {"phi_dyn_displacement", value(s.phi_dyn_displacement)},
                        {"phi_dyn_moment", value(s.phi_dyn_moment)}});
  return {{"trains", r.train_names},
          {"n_speeds", r.speeds_m_per_s.size()},
          {"n_threads", r.n_threads},
          {"wall_time_s", r.wall_time_s},
          {"sections", sections}};
}

}  // namespace viaduct::eurocode
