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

StructureModel StructureModel::build(const BridgeInput& bridge_in, const std::optional<TrackInput>& track) {
  StructureModel s;
  s.bridge_input_ = bridge_in;
  s.track_input_ = track;
  s.has_track_ = track.has_value();
  const double L = bridge_in.length_m();
  const int n_spans = static_cast<int>(bridge_in.spans_m.size());
  if (static_cast<int>(bridge_in.EI_Nm2.size()) != n_spans || static_cast<int>(bridge_in.mass_kg_per_m.size()) != n_spans)
    throw FieldError("bridge", static_cast<int>(bridge_in.EI_Nm2.size()) != n_spans ? "/EI_Nm2" : "/mass_kg_per_m",
                     "found " + std::to_string(bridge_in.EI_Nm2.size()) + " EI_Nm2 and " +
                         std::to_string(bridge_in.mass_kg_per_m.size()) + " mass_kg_per_m values, expected one value per span (" +
                         std::to_string(n_spans) + ")");

  // Supports: default rigid vertical, free rotation at every span end (simply supported / continuous).
  std::vector<BridgeSupport> supports = bridge_in.supports;
  if (supports.empty()) {
    double x = 0.0;
    supports.push_back({0.0, SupportStiffness::rigid(), SupportStiffness::free()});
    for (double span : bridge_in.spans_m) {
      x += span;
      supports.push_back({x, SupportStiffness::rigid(), SupportStiffness::free()});
    }
  }

  int next = 0;
  auto new_dof = [&] { return next++; };

  // ---- Rail beam: from −approach to L + after, element = sleeper spacing / n.
  if (track) {
    const TrackInput& tr = *track;
    const double h = tr.sleeper_spacing_m / tr.rail_elements_per_sleeper;
    const int n_sleeper_gaps = static_cast<int>(std::ceil((tr.approach_m + L + tr.after_m) / tr.sleeper_spacing_m - 1e-9));
    const int n_rail_el = n_sleeper_gaps * tr.rail_elements_per_sleeper;
    for (int i = 0; i <= n_rail_el; ++i) s.rail_.node_x.push_back(-tr.approach_m + i * h);
    s.rail_.EI.assign(n_rail_el, tr.rail_EI_Nm2);
    s.rail_.mu.assign(n_rail_el, tr.rail_mass_kg_per_m);
    // The rail's ends are clamped: beyond them the track is the rigid ground that wheels off the model
    // roll on, so a wheel enters and leaves with continuous position and slope (no impulse).
    for (int i = 0; i <= n_rail_el; ++i) {
      const bool end = (i == 0 || i == n_rail_el);
      s.rail_.w_dof.push_back(end ? -1 : new_dof());
      s.rail_.theta_dof.push_back(end ? -1 : new_dof());
    }
  }

  // ---- Bridge beam.
  s.bridge_.node_x = bridge_node_positions(bridge_in);
  const int n_br_el = s.bridge_.n_elements();
  {
    double span_end = bridge_in.spans_m[0];
    int span = 0;
    for (int e = 0; e < n_br_el; ++e) {
      const double xm = 0.5 * (s.bridge_.node_x[e] + s.bridge_.node_x[e + 1]);
      while (xm > span_end && span + 1 < n_spans) span_end += bridge_in.spans_m[++span];
      s.bridge_.EI.push_back(bridge_in.EI_Nm2[span]);
      s.bridge_.mu.push_back(bridge_in.mass_kg_per_m[span]);
    }
  }
  std::vector<char> w_fixed(s.bridge_.n_nodes(), 0), th_fixed(s.bridge_.n_nodes(), 0);
  std::vector<int> support_node;
  const double node_tol = 1e-6 * std::max(1.0, L);
  for (size_t k = 0; k < supports.size(); ++k) {
    const int node = s.bridge_.node_at(supports[k].x_m, node_tol);
    if (node < 0)
      throw FieldError("bridge", "/supports/" + std::to_string(k) + "/x_m",
                       "found " + format_number(supports[k].x_m) +
                           ", expected a node of the bridge mesh (a multiple of element_m = " +
                           format_number(bridge_in.element_m) + " within [0, " + format_number(L) + "])");
    if (std::find(support_node.begin(), support_node.end(), node) != support_node.end())
      throw FieldError(
          "bridge", "/supports/" + std::to_string(k) + "/x_m",
          "found " + format_number(supports[k].x_m) + ", where a support is already defined: expected each position once");
    support_node.push_back(node);
    if (supports[k].vertical.kind == SupportStiffness::Kind::rigid) w_fixed[node] = 1;
    if (supports[k].rotational.kind == SupportStiffness::Kind::rigid) th_fixed[node] = 1;
  }
  for (int i = 0; i < s.bridge_.n_nodes(); ++i) {
    s.bridge_.w_dof.push_back(w_fixed[i] ? -1 : new_dof());
    s.bridge_.theta_dof.push_back(th_fixed[i] ? -1 : new_dof());
  }

  Triplets tm, tk, tc, tmb, tkb;
  for (int e = 0; e < n_br_el; ++e) {
    const double h = s.bridge_.node_x[e + 1] - s.bridge_.node_x[e];
    const auto dofs = s.bridge_.element_dofs(e);
    add_element(tmb, dofs, beam_element_consistent_mass(s.bridge_.mu[e], h));
    add_element(tkb, dofs, beam_element_stiffness(s.bridge_.EI[e], h));
  }
  for (size_t k = 0; k < supports.size(); ++k) {
    const int node = support_node[k];
    if (supports[k].vertical.kind == SupportStiffness::Kind::elastic)
      add_link(tk, Terminal::single(s.bridge_.w_dof[node]), Terminal::ground(), supports[k].vertical.value);
    if (supports[k].rotational.kind == SupportStiffness::Kind::elastic)
      add_link(tk, Terminal::single(s.bridge_.theta_dof[node]), Terminal::ground(), supports[k].rotational.value);
  }

  // ---- Track layers under each sleeper (seed Figure 3).
  if (track) {
    const TrackInput& tr = *track;
    for (int e = 0; e < s.rail_.n_elements(); ++e) {
      const double h = s.rail_.node_x[e + 1] - s.rail_.node_x[e];
      const auto dofs = s.rail_.element_dofs(e);
      add_element(tm, dofs, beam_element_consistent_mass(s.rail_.mu[e], h));
      add_element(tk, dofs, beam_element_stiffness(s.rail_.EI[e], h));
    }
    const double transition = tr.end_transition_m < 0 ? std::min({12.0, tr.approach_m / 2, tr.after_m / 2}) : tr.end_transition_m;
    s.end_transition_m_ = std::max(0.0, transition);
    if (transition > 0 && (transition > tr.approach_m + node_tol || transition > tr.after_m + node_tol))
      throw FieldError("track", "/end_transition_m",
                       "found " + format_number(tr.end_transition_m) +
                           ", expected no longer than approach_m and after_m (the transition must end before the bridge)");
    for (int node = 0; node < s.rail_.n_nodes(); node += tr.rail_elements_per_sleeper) {
      const double x = s.rail_.node_x[node];
      SleeperRecord rec{x, new_dof(), -1, x > node_tol && x < L - node_tol};
      // Cosine ramp from end_stiffening at the rail's ends to 1 at end_transition_m from them.
      double stiffening = 1.0;
      const double from_end = std::min(x - s.rail_.x_begin(), s.rail_.x_end() - x);
      if (transition > 0 && from_end < transition)
        stiffening = 1.0 + (tr.end_stiffening - 1.0) * 0.5 * (1.0 + std::cos(M_PI * from_end / transition));
      const Terminal rail = Terminal::single(s.rail_.w_dof[node]);
      const Terminal sleeper = Terminal::single(rec.sleeper_dof);
      tm.emplace_back(rec.sleeper_dof, rec.sleeper_dof, tr.sleeper_mass_kg);
      add_link(tk, rail, sleeper, stiffening * tr.pad_stiffness_N_per_m);
      add_link(tc, rail, sleeper, tr.pad_damping_Ns_per_m);
      // Off the bridge the sub-ballast rests on rigid ground; on it, on the deck at the sleeper's x,
      // through the deck's Hermite shape functions (the constant T–B coupling of seed Eq. 4).
      const Terminal below =
          rec.on_bridge ? Terminal::from(beam_field_at(s.bridge_, x, BeamField::displacement)) : Terminal::ground();
      if (rec.on_bridge && !tr.ballast_on_bridge) {
        add_link(tk, sleeper, below, tr.under_sleeper_pad_stiffness_N_per_m);
        add_link(tc, sleeper, below, tr.under_sleeper_pad_damping_Ns_per_m);
      } else {
        rec.ballast_dof = new_dof();
        const Terminal ballast = Terminal::single(rec.ballast_dof);
        tm.emplace_back(rec.ballast_dof, rec.ballast_dof, tr.ballast_mass_kg);
        add_link(tk, sleeper, ballast, stiffening * tr.ballast_stiffness_N_per_m);
        add_link(tc, sleeper, ballast, tr.ballast_damping_Ns_per_m);
        add_link(tk, ballast, below, stiffening * tr.subballast_stiffness_N_per_m);
        add_link(tc, ballast, below, tr.subballast_damping_Ns_per_m);
      }
      s.sleepers_.push_back(rec);
    }
  }

  s.n_dofs_ = next;
  const int n = s.n_dofs_;
  s.M_bridge_ = to_sparse(n, tmb);
  const SparseMatrix K_bridge = to_sparse(n, tkb);
  s.M_ = to_sparse(n, tm) + s.M_bridge_;
  s.K_ = to_sparse(n, tk) + K_bridge;
  const SparseMatrix C_track = to_sparse(n, tc);

  // ---- Rayleigh damping of the bridge, fitted on the assembled structure's bridge-dominated modes.
  RayleighFit& fit = s.rayleigh_;
  fit.target_ratio = bridge_in.damping_ratio;
  const int mi = bridge_in.rayleigh_mode_i, mj = bridge_in.rayleigh_mode_j;
  if (mi < 1 || mj <= mi)
    throw FieldError("bridge", "/rayleigh_modes",
                     "found [" + std::to_string(mi) + ", " + std::to_string(mj) + "], expected two modes 1 <= i < j");
  if (bridge_in.damping_ratio > 0.0) {
    // A mode is bridge-dominated when most of its kinetic energy is in the deck: φᵀ M_B φ > 1/2. Look
    // among the lowest modes first; a stiff short bridge can sit above the track's own modes, and then
    // each target is sought near the bare bridge's frequency instead (the mode with most deck energy).
    std::vector<std::pair<double, Eigen::VectorXd>> targets;  // (frequency, M-normalised shape)
    for (int n_try = mj + 2; n_try <= 64 && n_try < n; n_try *= 2) {
      const ModalResult modes = compute_modes(s.K_, s.M_, n_try);
      targets.clear();
      for (int k = 0; k < n_try && static_cast<int>(targets.size()) < mj; ++k) {
        const Eigen::VectorXd phi = modes.shapes.col(k);
        if (phi.dot(s.M_bridge_ * phi) > 0.5) targets.emplace_back(modes.frequencies_hz[k], phi);
      }
      if (static_cast<int>(targets.size()) == mj) break;
    }
    if (static_cast<int>(targets.size()) < mj) {
      if (!track)
        throw FieldError(
            "bridge", "/rayleigh_modes",
            "found [" + std::to_string(mi) + ", " + std::to_string(mj) + "], but the bridge mesh has fewer modes than asked");
      BridgeInput bare_in = bridge_in;
      bare_in.damping_ratio = 0.0;
      const StructureModel bare = StructureModel::build(bare_in, std::nullopt);
      const ModalResult bare_modes = compute_modes(bare.stiffness(), bare.mass(), mj);
      targets.clear();
      for (int k = 0; k < mj; ++k) {
        const ModalResult near = compute_modes_near(s.K_, s.M_, std::min(12, n - 1), bare_modes.frequencies_hz[k]);
        int best = 0;
        double best_fraction = -1.0;
        for (int q = 0; q < static_cast<int>(near.frequencies_hz.size()); ++q) {
          const Eigen::VectorXd phi = near.shapes.col(q);
          const double fr = phi.dot(s.M_bridge_ * phi);
          if (fr > best_fraction) best_fraction = fr, best = q;
        }
        targets.emplace_back(near.frequencies_hz[best], near.shapes.col(best));
      }
    }
    Eigen::Matrix2d A;
    Eigen::Vector2d b;
    int row = 0;
    for (int k : {mi - 1, mj - 1}) {
      const Eigen::VectorXd& phi = targets[k].second;
      const double omega = 2 * M_PI * targets[k].first;
      A(row, 0) = phi.dot(s.M_bridge_ * phi);
      A(row, 1) = phi.dot(K_bridge * phi);
      b(row) = 2.0 * bridge_in.damping_ratio * omega;  // φᵀMφ = 1
      ++row;
    }
    const Eigen::Vector2d ab = A.fullPivLu().solve(b);
    fit.alpha_per_s = ab(0);
    fit.beta_s = ab(1);
    fit.frequency_i_hz = targets[mi - 1].first;
    fit.frequency_j_hz = targets[mj - 1].first;
  }
  s.C_ = C_track + fit.alpha_per_s * s.M_bridge_ + fit.beta_s * K_bridge;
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

}  // namespace viaduct
