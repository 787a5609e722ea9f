#include "engine/structure.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/modes.hpp"
#include "input/json_input.hpp"

namespace viaduct {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

void add_element(Triplets& t, const std::array<int, 4>& dofs, const ElementMatrix& m) {
  for (int r = 0; r < 4; ++r) {
    if (dofs[r] < 0) continue;
    for (int c = 0; c < 4; ++c)
      if (dofs[c] >= 0) t.emplace_back(dofs[r], dofs[c], m[4 * r + c]);
  }
}

// A point of the structure for a spring or dashpot end: a combination of DOFs, or rigid ground.
struct Terminal {
  std::array<int, 4> dof{-1, -1, -1, -1};
  std::array<double, 4> weight{};
  static Terminal ground() { return {}; }
  static Terminal single(int d) {
    Terminal t;
    t.dof[0] = d;
    t.weight[0] = 1.0;
    return t;
  }
  static Terminal from(const DofCombination& c) { return {c.dof, c.weight}; }
};

// Spring (or dashpot) k between the relative motion u_a − u_b: adds k·(w_a − w_b)(w_a − w_b)ᵀ.
void add_link(Triplets& t, const Terminal& a, const Terminal& b, double k) {
  if (k == 0.0) return;
  std::array<int, 8> d{};
  std::array<double, 8> w{};
  int n = 0;
  for (int i = 0; i < 4; ++i)
    if (a.dof[i] >= 0) d[n] = a.dof[i], w[n++] = a.weight[i];
  for (int i = 0; i < 4; ++i)
    if (b.dof[i] >= 0) d[n] = b.dof[i], w[n++] = -b.weight[i];
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) t.emplace_back(d[r], d[c], k * w[r] * w[c]);
}

SparseMatrix to_sparse(int n, const Triplets& t) {
  SparseMatrix m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

}  // namespace

std::vector<double> bridge_node_positions(const BridgeInput& bridge) {
  if (bridge.spans_m.empty()) throw FieldError("bridge", "/spans_m", "found none, expected at least one span");
  if (!(bridge.element_m > 0))
    throw FieldError("bridge", "/element_m", "found " + format_number(bridge.element_m) + ", expected > 0");
  std::vector<double> x{0.0};
  double start = 0.0;
  for (size_t s = 0; s < bridge.spans_m.size(); ++s) {
    const double L = bridge.spans_m[s];
    const double ratio = L / bridge.element_m;
    const long n = std::lround(ratio);
    if (n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-6 * std::max(1.0, ratio)) {
      const long lo = std::max(1L, static_cast<long>(std::floor(ratio))), hi = lo + 1;
      throw FieldError("bridge", "/element_m",
                       "found " + format_number(bridge.element_m) + " does not divide span " + std::to_string(s + 1) + " (" +
                           format_number(L) + " m) into whole elements: expected L/n, e.g. " + format_number(L / hi) + " or " +
                           format_number(L / lo));
    }
    for (long i = 1; i <= n; ++i) x.push_back(start + L * static_cast<double>(i) / static_cast<double>(n));
    start += L;
  }
  return x;
}

namespace {

// DOF numbering and the matrices' triplets while a model is assembled.
struct Assembly {
  int next = 0;
  Triplets tm, tk, tc;  // everything but the deck beam: mass, stiffness, damping (the track)
  Triplets tmb, tkb;    // the deck beam's mass and stiffness (Rayleigh damping is fitted on them)
  int new_dof() { return next++; }
};

void check_span_properties(const BridgeInput& b) {
  const std::size_t n_spans = b.spans_m.size();
  if (b.EI_Nm2.size() != n_spans || b.mass_kg_per_m.size() != n_spans)
    throw FieldError("bridge", b.EI_Nm2.size() != n_spans ? "/EI_Nm2" : "/mass_kg_per_m",
                     "found " + std::to_string(b.EI_Nm2.size()) + " EI_Nm2 and " + std::to_string(b.mass_kg_per_m.size()) +
                         " mass_kg_per_m values, expected one value per span (" + std::to_string(n_spans) + ")");
}

// The rail beam from −approach to L + after, element = sleeper spacing / n, its DOFs numbered first.
// Its ends are clamped: beyond them the track is the rigid ground that wheels off the model roll on,
// so a wheel enters and leaves with continuous position and slope (no impulse).
BeamMesh rail_mesh(const TrackInput& tr, double L, Assembly& a) {
  BeamMesh rail;
  const double h = tr.sleeper_spacing_m / tr.rail_elements_per_sleeper;
  const int n_sleeper_gaps = static_cast<int>(std::ceil((tr.approach_m + L + tr.after_m) / tr.sleeper_spacing_m - 1e-9));
  const int n_rail_el = n_sleeper_gaps * tr.rail_elements_per_sleeper;
  for (int i = 0; i <= n_rail_el; ++i) rail.node_x.push_back(-tr.approach_m + i * h);
  rail.EI.assign(n_rail_el, tr.rail_EI_Nm2);
  rail.mu.assign(n_rail_el, tr.rail_mass_kg_per_m);
  for (int i = 0; i <= n_rail_el; ++i) {
    const bool end = (i == 0 || i == n_rail_el);
    rail.w_dof.push_back(end ? -1 : a.new_dof());
    rail.theta_dof.push_back(end ? -1 : a.new_dof());
  }
  return rail;
}

// The deck beam's nodes and each element's span properties (no DOFs yet).
BeamMesh bridge_mesh(const BridgeInput& b) {
  BeamMesh bridge;
  bridge.node_x = bridge_node_positions(b);
  double span_end = b.spans_m[0];
  int span = 0;
  for (int e = 0; e < bridge.n_elements(); ++e) {
    const double xm = 0.5 * (bridge.node_x[e] + bridge.node_x[e + 1]);
    while (xm > span_end && span + 1 < static_cast<int>(b.spans_m.size())) span_end += b.spans_m[++span];
    bridge.EI.push_back(b.EI_Nm2[span]);
    bridge.mu.push_back(b.mass_kg_per_m[span]);
  }
  return bridge;
}

// The deck's DOFs, numbered with the rigid support conditions removed; returns each support's node.
std::vector<int> number_bridge_dofs(const BridgeInput& b, const std::vector<BridgeSupport>& supports, double node_tol,
                                    BeamMesh& bridge, Assembly& a) {
  std::vector<char> w_fixed(bridge.n_nodes(), 0), th_fixed(bridge.n_nodes(), 0);
  std::vector<int> support_node;
  for (size_t k = 0; k < supports.size(); ++k) {
    const int node = bridge.node_at(supports[k].x_m, node_tol);
    if (node < 0)
      throw FieldError("bridge", "/supports/" + std::to_string(k) + "/x_m",
                       "found " + format_number(supports[k].x_m) +
                           ", expected a node of the bridge mesh (a multiple of element_m = " + format_number(b.element_m) +
                           " within [0, " + format_number(b.length_m()) + "])");
    if (std::find(support_node.begin(), support_node.end(), node) != support_node.end())
      throw FieldError(
          "bridge", "/supports/" + std::to_string(k) + "/x_m",
          "found " + format_number(supports[k].x_m) + ", where a support is already defined: expected each position once");
    support_node.push_back(node);
    if (supports[k].vertical.kind == SupportStiffness::Kind::rigid) w_fixed[node] = 1;
    if (supports[k].rotational.kind == SupportStiffness::Kind::rigid) th_fixed[node] = 1;
  }
  for (int i = 0; i < bridge.n_nodes(); ++i) {
    bridge.w_dof.push_back(w_fixed[i] ? -1 : a.new_dof());
    bridge.theta_dof.push_back(th_fixed[i] ? -1 : a.new_dof());
  }
  return support_node;
}

// The deck's consistent mass and stiffness, and the elastic supports' springs.
void add_bridge(const BeamMesh& bridge, const std::vector<BridgeSupport>& supports, const std::vector<int>& support_node,
                Assembly& a) {
  for (int e = 0; e < bridge.n_elements(); ++e) {
    const double h = bridge.node_x[e + 1] - bridge.node_x[e];
    const auto dofs = bridge.element_dofs(e);
    add_element(a.tmb, dofs, beam_element_consistent_mass(bridge.mu[e], h));
    add_element(a.tkb, dofs, beam_element_stiffness(bridge.EI[e], h));
  }
  for (size_t k = 0; k < supports.size(); ++k) {
    const int node = support_node[k];
    if (supports[k].vertical.kind == SupportStiffness::Kind::elastic)
      add_link(a.tk, Terminal::single(bridge.w_dof[node]), Terminal::ground(), supports[k].vertical.value);
    if (supports[k].rotational.kind == SupportStiffness::Kind::elastic)
      add_link(a.tk, Terminal::single(bridge.theta_dof[node]), Terminal::ground(), supports[k].rotational.value);
  }
}

// The length of the stiffened transition at each end of the rail (default min(12 m, approach/2,
// after/2)), which must end before the bridge.
double checked_end_transition_m(const TrackInput& tr, double node_tol) {
  const double transition = tr.end_transition_m < 0 ? std::min({12.0, tr.approach_m / 2, tr.after_m / 2}) : tr.end_transition_m;
  if (transition > 0 && (transition > tr.approach_m + node_tol || transition > tr.after_m + node_tol))
    throw FieldError("track", "/end_transition_m",
                     "found " + format_number(tr.end_transition_m) +
                         ", expected no longer than approach_m and after_m (the transition must end before the bridge)");
  return transition;
}

// The rail's elements and the track layers under each sleeper (seed Figure 3): pad, sleeper, ballast
// and sub-ballast, on rigid ground off the bridge and on the deck on it.
std::vector<SleeperRecord> add_track(const TrackInput& tr, const BeamMesh& rail, const BeamMesh& bridge, double L,
                                     double transition, double node_tol, Assembly& a) {
  for (int e = 0; e < rail.n_elements(); ++e) {
    const double h = rail.node_x[e + 1] - rail.node_x[e];
    const auto dofs = rail.element_dofs(e);
    add_element(a.tm, dofs, beam_element_consistent_mass(rail.mu[e], h));
    add_element(a.tk, dofs, beam_element_stiffness(rail.EI[e], h));
  }
  std::vector<SleeperRecord> sleepers;
  for (int node = 0; node < rail.n_nodes(); node += tr.rail_elements_per_sleeper) {
    const double x = rail.node_x[node];
    SleeperRecord rec{x, a.new_dof(), -1, x > node_tol && x < L - node_tol};
    // Cosine ramp from end_stiffening at the rail's ends to 1 at end_transition_m from them.
    double stiffening = 1.0;
    const double from_end = std::min(x - rail.x_begin(), rail.x_end() - x);
    if (transition > 0 && from_end < transition)
      stiffening = 1.0 + (tr.end_stiffening - 1.0) * 0.5 * (1.0 + std::cos(M_PI * from_end / transition));
    const Terminal rail_node = Terminal::single(rail.w_dof[node]);
    const Terminal sleeper = Terminal::single(rec.sleeper_dof);
    a.tm.emplace_back(rec.sleeper_dof, rec.sleeper_dof, tr.sleeper_mass_kg);
    add_link(a.tk, rail_node, sleeper, stiffening * tr.pad_stiffness_N_per_m);
    add_link(a.tc, rail_node, sleeper, tr.pad_damping_Ns_per_m);
    // Off the bridge the sub-ballast rests on rigid ground; on it, on the deck at the sleeper's x,
    // through the deck's Hermite shape functions (the constant T–B coupling of seed Eq. 4).
    const Terminal below = rec.on_bridge ? Terminal::from(beam_field_at(bridge, x, BeamField::displacement)) : Terminal::ground();
    if (rec.on_bridge && !tr.ballast_on_bridge) {
      add_link(a.tk, sleeper, below, tr.under_sleeper_pad_stiffness_N_per_m);
      add_link(a.tc, sleeper, below, tr.under_sleeper_pad_damping_Ns_per_m);
    } else {
      rec.ballast_dof = a.new_dof();
      const Terminal ballast = Terminal::single(rec.ballast_dof);
      a.tm.emplace_back(rec.ballast_dof, rec.ballast_dof, tr.ballast_mass_kg);
      add_link(a.tk, sleeper, ballast, stiffening * tr.ballast_stiffness_N_per_m);
      add_link(a.tc, sleeper, ballast, tr.ballast_damping_Ns_per_m);
      add_link(a.tk, ballast, below, stiffening * tr.subballast_stiffness_N_per_m);
      add_link(a.tc, ballast, below, tr.subballast_damping_Ns_per_m);
    }
    sleepers.push_back(rec);
  }
  return sleepers;
}

using ModeTarget = std::pair<double, Eigen::VectorXd>;  // (frequency, M-normalised shape)

// The assembled structure's first mj bridge-dominated modes: those with most of their kinetic energy in
// the deck, φᵀ M_B φ > 1/2, sought among the lowest modes first. A stiff short bridge can sit above the
// track's own modes; then each is sought near the bare bridge's frequency (the mode with most deck energy).
std::vector<ModeTarget> bridge_dominated_modes(const SparseMatrix& K, const SparseMatrix& M, const SparseMatrix& M_bridge,
                                               const BridgeInput& bridge_in, bool has_track) {
  const int mi = bridge_in.rayleigh_mode_i, mj = bridge_in.rayleigh_mode_j;
  const int n = static_cast<int>(K.rows());
  std::vector<ModeTarget> targets;
  for (int n_try = mj + 2; n_try <= 64 && n_try < n; n_try *= 2) {
    const ModalResult modes = compute_modes(K, M, n_try);
    targets.clear();
    for (int k = 0; k < n_try && static_cast<int>(targets.size()) < mj; ++k) {
      const Eigen::VectorXd phi = modes.shapes.col(k);
      if (phi.dot(M_bridge * phi) > 0.5) targets.emplace_back(modes.frequencies_hz[k], phi);
    }
    if (static_cast<int>(targets.size()) == mj) return targets;
  }
  if (!has_track)
    throw FieldError(
        "bridge", "/rayleigh_modes",
        "found [" + std::to_string(mi) + ", " + std::to_string(mj) + "], but the bridge mesh has fewer modes than asked");
  BridgeInput bare_in = bridge_in;
  bare_in.damping_ratio = 0.0;
  const StructureModel bare = StructureModel::build(bare_in, std::nullopt);
  const ModalResult bare_modes = compute_modes(bare.stiffness(), bare.mass(), mj);
  targets.clear();
  for (int k = 0; k < mj; ++k) {
    const ModalResult near = compute_modes_near(K, M, std::min(12, n - 1), bare_modes.frequencies_hz[k]);
    int best = 0;
    double best_fraction = -1.0;
    for (int q = 0; q < static_cast<int>(near.frequencies_hz.size()); ++q) {
      const Eigen::VectorXd phi = near.shapes.col(q);
      const double fr = phi.dot(M_bridge * phi);
      if (fr > best_fraction) best_fraction = fr, best = q;
    }
    targets.emplace_back(near.frequencies_hz[best], near.shapes.col(best));
  }
  return targets;
}

// Rayleigh damping C_B = α M_B + β K_B of the bridge with the ratio ζ at its modes i and j, fitted on
// the assembled structure's bridge-dominated modes: φᵀ(α M_B + β K_B)φ = 2ζω with φᵀMφ = 1.
RayleighFit fit_rayleigh(const SparseMatrix& K, const SparseMatrix& M, const SparseMatrix& M_bridge, const SparseMatrix& K_bridge,
                         const BridgeInput& bridge_in, bool has_track) {
  RayleighFit fit;
  fit.target_ratio = bridge_in.damping_ratio;
  const int mi = bridge_in.rayleigh_mode_i, mj = bridge_in.rayleigh_mode_j;
  if (mi < 1 || mj <= mi)
    throw FieldError("bridge", "/rayleigh_modes",
                     "found [" + std::to_string(mi) + ", " + std::to_string(mj) + "], expected two modes 1 <= i < j");
  if (!(bridge_in.damping_ratio > 0.0)) return fit;
  const std::vector<ModeTarget> targets = bridge_dominated_modes(K, M, M_bridge, bridge_in, has_track);
  Eigen::Matrix2d A;
  Eigen::Vector2d b;
  int row = 0;
  for (int k : {mi - 1, mj - 1}) {
    const Eigen::VectorXd& phi = targets[k].second;
    const double omega = 2 * M_PI * targets[k].first;
    A(row, 0) = phi.dot(M_bridge * phi);
    A(row, 1) = phi.dot(K_bridge * phi);
    b(row) = 2.0 * bridge_in.damping_ratio * omega;  // φᵀMφ = 1
    ++row;
  }
  const Eigen::Vector2d ab = A.fullPivLu().solve(b);
  fit.alpha_per_s = ab(0);
  fit.beta_s = ab(1);
  fit.frequency_i_hz = targets[mi - 1].first;
  fit.frequency_j_hz = targets[mj - 1].first;
  return fit;
}

}  // namespace

StructureModel StructureModel::build(const BridgeInput& bridge_in, const std::optional<TrackInput>& track) {
  StructureModel s;
  s.bridge_input_ = bridge_in;
  s.track_input_ = track;
  s.has_track_ = track.has_value();
  const double L = bridge_in.length_m();
  check_span_properties(bridge_in);
  const std::vector<BridgeSupport> supports = supports_of(bridge_in);
  const double node_tol = 1e-6 * std::max(1.0, L);
  Assembly a;
  // DOFs: the rail's first, then the deck's, then each sleeper's and ballast's.
  if (track) s.rail_ = rail_mesh(*track, L, a);
  s.bridge_ = bridge_mesh(bridge_in);
  const std::vector<int> support_node = number_bridge_dofs(bridge_in, supports, node_tol, s.bridge_, a);
  add_bridge(s.bridge_, supports, support_node, a);
  if (track) {
    const double transition = checked_end_transition_m(*track, node_tol);
    s.end_transition_m_ = std::max(0.0, transition);
    s.sleepers_ = add_track(*track, s.rail_, s.bridge_, L, transition, node_tol, a);
  }

  s.n_dofs_ = a.next;
  const int n = s.n_dofs_;
  s.M_bridge_ = to_sparse(n, a.tmb);
  const SparseMatrix K_bridge = to_sparse(n, a.tkb);
  s.M_ = to_sparse(n, a.tm) + s.M_bridge_;
  s.K_ = to_sparse(n, a.tk) + K_bridge;
  const SparseMatrix C_track = to_sparse(n, a.tc);
  s.rayleigh_ = fit_rayleigh(s.K_, s.M_, s.M_bridge_, K_bridge, bridge_in, s.has_track_);
  s.C_ = C_track + s.rayleigh_.alpha_per_s * s.M_bridge_ + s.rayleigh_.beta_s * K_bridge;
  s.C_.makeCompressed();
  return s;
}

double StructureModel::bridge_moment(const double* q, int stride, double x_m) const {
  const double tol = 1e-9 * std::max(1.0, bridge_.x_end());
  const int node = bridge_.node_at(x_m, tol);
  auto element_curvature = [&](int e, double xi) {
    const double h = bridge_.node_x[e + 1] - bridge_.node_x[e];
    const HermiteShape sh = hermite_shape(xi, h);
    const auto dofs = bridge_.element_dofs(e);
    double c = 0.0;
    for (int i = 0; i < 4; ++i)
      if (dofs[i] >= 0) c += sh.ddN[i] * q[static_cast<std::ptrdiff_t>(dofs[i]) * stride];
    return bridge_.EI[e] * c;
  };
  if (node > 0 && node < bridge_.n_nodes() - 1) return 0.5 * (element_curvature(node - 1, 1.0) + element_curvature(node, 0.0));
  double xi = 0.0;
  const int e = bridge_.element_at(x_m, &xi);
  return element_curvature(e, xi);
}

std::vector<BridgeSupport> supports_of(const BridgeInput& b) {
  if (!b.supports.empty()) return b.supports;
  std::vector<BridgeSupport> supports{{0.0, SupportStiffness::rigid(), SupportStiffness::free()}};
  double x = 0.0;
  for (double span : b.spans_m) {
    x += span;
    supports.push_back({x, SupportStiffness::rigid(), SupportStiffness::free()});
  }
  return supports;
}

}  // namespace viaduct
