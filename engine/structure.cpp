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

// A point of the structure for a spring or dashpot end: a combination of DOFs, or rigid ground. Six terms:
// a deck with torsion is read on the track's line, w (four Hermite terms) + e·φ (two linear ones).
struct Terminal {
  std::array<int, 6> dof{-1, -1, -1, -1, -1, -1};
  std::array<double, 6> weight{};
  static Terminal ground() { return {}; }
  static Terminal single(int d) {
    Terminal t;
    t.dof[0] = d;
    t.weight[0] = 1.0;
    return t;
  }
  static Terminal from(const DofCombination& c, const TwistCombination& twist = {}) {
    Terminal t;
    for (int i = 0; i < 4; ++i) t.dof[i] = c.dof[i], t.weight[i] = c.weight[i];
    for (int i = 0; i < 2; ++i) t.dof[4 + i] = twist.dof[i], t.weight[4 + i] = twist.weight[i];
    return t;
  }
};

// Spring (or dashpot) k between the relative motion u_a − u_b: adds k·(w_a − w_b)(w_a − w_b)ᵀ.
void add_link(Triplets& t, const Terminal& a, const Terminal& b, double k) {
  if (k == 0.0) return;
  std::array<int, 12> d{};
  std::array<double, 12> w{};
  int n = 0;
  for (int i = 0; i < 6; ++i)
    if (a.dof[i] >= 0) d[n] = a.dof[i], w[n++] = a.weight[i];
  for (int i = 0; i < 6; ++i)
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
  const std::vector<DeckExtent> decks = deck_extents(bridge);
  std::vector<double> x{0.0};
  double start = 0.0;
  for (size_t s = 0; s < bridge.spans_m.size(); ++s) {
    const double L = bridge.spans_m[s];
    if (s < bridge.segments.size() && !bridge.segments[s].empty()) {
      // A span of segments (issue 39): a node at every segment's end, each segment in whole elements of at
      // most element_m.
      double at = 0.0;
      const std::vector<SpanSegment>& segs = bridge.segments[s];
      for (std::size_t k = 0; k < segs.size(); ++k) {
        const long n = std::max(1L, static_cast<long>(std::ceil(segs[k].length_m / bridge.element_m - 1e-9)));
        for (long i = 1; i <= n; ++i)
          x.push_back(k + 1 == segs.size() && i == n
                          ? start + L
                          : start + at + segs[k].length_m * static_cast<double>(i) / static_cast<double>(n));
        at += segs[k].length_m;
      }
    } else {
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
    }
    start += L;
    // A viaduct: the next deck starts a joint gap further on, its first node apart from this deck's last.
    if (std::find_if(decks.begin(), decks.end(), [&](const DeckExtent& d) { return d.first_span == int(s) + 1; }) !=
        decks.end()) {
      start += bridge.joint_gap_m;
      x.push_back(start);
    }
  }
  return x;
}

std::vector<DeckExtent> deck_extents(const BridgeInput& b) {
  const int n_spans = static_cast<int>(b.spans_m.size());
  std::vector<int> counts = b.deck_spans;
  if (counts.empty()) counts.push_back(n_spans);
  int total = 0;
  for (std::size_t d = 0; d < counts.size(); ++d) {
    if (counts[d] < 1)
      throw FieldError("bridge", "/decks/" + std::to_string(d) + "/spans_m",
                       "found " + std::to_string(counts[d]) + " spans, expected at least one span per deck");
    total += counts[d];
  }
  if (total != n_spans)
    throw FieldError("bridge", "/decks",
                     "found decks of " + std::to_string(total) + " spans in all, expected the " + std::to_string(n_spans) +
                         " spans of the bridge");
  if (counts.size() > 1 && !(b.joint_gap_m >= min_joint_gap_m))
    throw FieldError("bridge", "/joint_gap_m",
                     "found " + format_number(b.joint_gap_m) + " m, expected at least " + format_number(min_joint_gap_m) +
                         " m between two decks (deck ends in contact are one continuous deck, not a joint)");
  std::vector<DeckExtent> decks;
  double x = 0.0;
  int span = 0;
  for (std::size_t d = 0; d < counts.size(); ++d) {
    DeckExtent e;
    e.x_begin_m = x;
    e.first_span = span;
    e.n_spans = counts[d];
    for (int k = 0; k < counts[d]; ++k) x += b.spans_m[static_cast<std::size_t>(span++)];
    e.x_end_m = x;
    decks.push_back(e);
    x += b.joint_gap_m;
  }
  return decks;
}

BridgeInput deck_alone(const BridgeInput& b, int d) {
  const std::vector<DeckExtent> decks = deck_extents(b);
  const DeckExtent& e = decks.at(static_cast<std::size_t>(d));
  BridgeInput one = b;
  one.deck_spans.clear();
  one.joint_gap_m = 0.0;
  one.damping_ratio = b.damping_ratio_of_deck(d);  // its own ratio (issue 39)
  one.deck_damping_ratio.clear();
  auto part = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + e.first_span, v.begin() + e.first_span + e.n_spans);
  };
  one.spans_m = part(b.spans_m);
  one.EI_Nm2 = part(b.EI_Nm2);
  one.mass_kg_per_m = part(b.mass_kg_per_m);
  one.segments.clear();
  if (!b.segments.empty()) one.segments.assign(b.segments.begin() + e.first_span, b.segments.begin() + e.first_span + e.n_spans);
  if (b.has_lateral()) one.EI_lateral_Nm2 = part(b.EI_lateral_Nm2);
  if (b.has_torsion()) {
    one.GJ_Nm2 = part(b.GJ_Nm2);
    one.torsional_inertia_kgm2_per_m = part(b.torsional_inertia_kgm2_per_m);
  }
  one.supports.clear();
  const double tol = 1e-6 * std::max(1.0, b.length_m());
  for (const BridgeSupport& sup : b.supports)
    if (sup.x_m >= e.x_begin_m - tol && sup.x_m <= e.x_end_m + tol) {
      BridgeSupport local = sup;
      local.x_m = std::clamp(sup.x_m - e.x_begin_m, 0.0, e.x_end_m - e.x_begin_m);
      one.supports.push_back(local);
    }
  if (!b.supports.empty() && one.supports.empty())
    throw FieldError("bridge", "/decks/" + std::to_string(d) + "/supports",
                     "found none on deck " + std::to_string(d + 1) + ", expected its supports (a deck without supports falls)");
  return one;
}

namespace {

// DOF numbering and the matrices' triplets while a model is assembled.
struct Assembly {
  int next = 0;
  Triplets tm, tk, tc;                       // everything but the deck beam: mass, stiffness, damping (the track)
  Triplets tmb, tkb;                         // the deck beam's mass and stiffness (Rayleigh damping is fitted on them)
  std::vector<Triplets> deck_tmb, deck_tkb;  // a viaduct's: each deck's own
  Triplets tmt, tkt;                         // the deck's torsion (issue 40), empty without it
  std::vector<Triplets> deck_tmt, deck_tkt;
  int new_dof() { return next++; }
};

void check_span_properties(const BridgeInput& b) {
  const std::size_t n_spans = b.spans_m.size();
  if (b.EI_Nm2.size() != n_spans || b.mass_kg_per_m.size() != n_spans)
    throw FieldError("bridge", b.EI_Nm2.size() != n_spans ? "/EI_Nm2" : "/mass_kg_per_m",
                     "found " + std::to_string(b.EI_Nm2.size()) + " EI_Nm2 and " + std::to_string(b.mass_kg_per_m.size()) +
                         " mass_kg_per_m values, expected one value per span (" + std::to_string(n_spans) + ")");
  if (!b.segments.empty() && b.segments.size() != n_spans)
    throw FieldError("bridge", "/segments",
                     "found " + std::to_string(b.segments.size()) + " lists of segments, expected one per span (" +
                         std::to_string(n_spans) + ")");
  for (std::size_t s = 0; s < b.segments.size(); ++s) {
    double total = 0.0;
    for (const SpanSegment& g : b.segments[s]) total += g.length_m;
    if (!b.segments[s].empty() && !(std::abs(total - b.spans_m[s]) <= 1e-6 * b.spans_m[s]))
      throw FieldError("bridge", "/segments/" + std::to_string(s),
                       "found segments of " + format_number(total) + " m in all, expected the span's " +
                           format_number(b.spans_m[s]) + " m: a span's segments add up to its length");
  }
  if (b.has_torsion() && (b.GJ_Nm2.size() != n_spans || b.torsional_inertia_kgm2_per_m.size() != n_spans))
    throw FieldError("bridge", b.GJ_Nm2.size() != n_spans ? "/GJ_Nm2" : "/torsional_inertia_kgm2_per_m",
                     "found " + std::to_string(b.GJ_Nm2.size()) + " GJ_Nm2 and " +
                         std::to_string(b.torsional_inertia_kgm2_per_m.size()) +
                         " torsional_inertia_kgm2_per_m values, expected one value per span (" + std::to_string(n_spans) + ")");
  if (!b.track_eccentricity_m.empty() &&
      (b.loaded_track < 0 || b.loaded_track >= static_cast<int>(b.track_eccentricity_m.size())))
    throw FieldError("bridge", "/loaded_track",
                     "found " + std::to_string(b.loaded_track) + ", expected a track of /bridge/tracks (0 to " +
                         std::to_string(b.track_eccentricity_m.size() - 1) + ")");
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

// An element's EI and mass: its span's, or in a span of segments its segment's (issue 39); x_m is the
// element's middle, span_end the span's right end on the same axis.
void push_element_properties(const BridgeInput& b, std::size_t span, double x_m, double span_end, BeamMesh& bridge) {
  double EI = b.EI_Nm2[span], mu = b.mass_kg_per_m[span];
  if (span < b.segments.size()) {
    double x = x_m - (span_end - b.spans_m[span]);
    for (const SpanSegment& s : b.segments[span]) {
      EI = s.EI_Nm2;
      mu = s.mass_kg_per_m;
      if (x < s.length_m) break;
      x -= s.length_m;
    }
  }
  bridge.EI.push_back(EI);
  bridge.mu.push_back(mu);
}

// The deck beam's nodes and each element's span properties (no DOFs yet).
BeamMesh bridge_mesh(const BridgeInput& b, std::vector<DeckExtent>& decks) {
  BeamMesh bridge;
  bridge.node_x = bridge_node_positions(b);
  if (decks.size() > 1) {
    // A viaduct: each element takes its span's properties; between two decks a joint element (none).
    bridge.joint.assign(static_cast<std::size_t>(bridge.n_elements()), 0);
    std::size_t d = 0;
    int span = 0;
    double span_end = b.spans_m[0];
    decks[0].first_node = 0;
    for (int e = 0; e < bridge.n_elements(); ++e) {
      const double xm = 0.5 * (bridge.node_x[e] + bridge.node_x[e + 1]);
      if (xm > decks[d].x_end_m) {  // the joint after deck d
        decks[d].last_node = e;
        decks[d + 1].first_node = e + 1;
        bridge.joint[static_cast<std::size_t>(e)] = 1;
        bridge.EI.push_back(0.0);
        bridge.mu.push_back(0.0);
        ++d;
        span = decks[d].first_span;
        span_end = decks[d].x_begin_m + b.spans_m[static_cast<std::size_t>(span)];
        continue;
      }
      while (xm > span_end && span + 1 < decks[d].first_span + decks[d].n_spans)
        span_end += b.spans_m[static_cast<std::size_t>(++span)];
      push_element_properties(b, static_cast<std::size_t>(span), xm, span_end, bridge);
    }
    decks.back().last_node = bridge.n_nodes() - 1;
    return bridge;
  }
  decks[0].first_node = 0;
  decks[0].last_node = bridge.n_nodes() - 1;
  double span_end = b.spans_m[0];
  int span = 0;
  for (int e = 0; e < bridge.n_elements(); ++e) {
    const double xm = 0.5 * (bridge.node_x[e] + bridge.node_x[e + 1]);
    while (xm > span_end && span + 1 < static_cast<int>(b.spans_m.size())) span_end += b.spans_m[++span];
    push_element_properties(b, static_cast<std::size_t>(span), xm, span_end, bridge);
  }
  return bridge;
}

// A deck with torsion (issue 40): each element's GJ and polar mass moment from its span (a joint: none),
// found as bridge_mesh found EI, and the loaded track's eccentricity.
void add_torsion_properties(const BridgeInput& b, BeamMesh& bridge) {
  if (!b.has_torsion()) return;
  bridge.eccentricity_m = b.loaded_eccentricity_m();
  std::vector<double> span_end;  // each span's end on the line's x, joint gaps counted
  for (const DeckExtent& d : deck_extents(b)) {
    double x = d.x_begin_m;
    for (int k = 0; k < d.n_spans; ++k) span_end.push_back(x += b.spans_m[static_cast<std::size_t>(d.first_span + k)]);
  }
  std::size_t span = 0;
  for (int e = 0; e < bridge.n_elements(); ++e) {
    const double xm = 0.5 * (bridge.node_x[e] + bridge.node_x[e + 1]);
    while (xm > span_end[span] && span + 1 < span_end.size()) ++span;
    const bool joint = bridge.is_joint(e);
    bridge.GJ.push_back(joint ? 0.0 : b.GJ_Nm2[span]);
    bridge.Ip.push_back(joint ? 0.0 : b.torsional_inertia_kgm2_per_m[span]);
  }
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
    // Torsion (issue 40): fork supports, the twist restrained at every support whatever its vertical kind.
    if (b.has_torsion())
      bridge.twist_dof.push_back(std::find(support_node.begin(), support_node.end(), i) != support_node.end() ? -1 : a.new_dof());
  }
  return support_node;
}

// Saint-Venant torsion of element e (issue 40): GJ/h [1 −1; −1 1], I_p h/6 [2 1; 1 2] on (φ₁, φ₂); a
// viaduct's deck d gets its own copy for its Rayleigh damping.
void add_torsion_element(const BeamMesh& bridge, int e, double h, const std::size_t* deck, Assembly& a) {
  const std::array<int, 2> dofs{bridge.twist_dof[e], bridge.twist_dof[e + 1]};
  const TorsionMatrix k = torsion_element_stiffness(bridge.GJ[e], h), m = torsion_element_consistent_mass(bridge.Ip[e], h);
  auto add = [&](Triplets& t, const TorsionMatrix& mat) {
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        if (dofs[r] >= 0 && dofs[c] >= 0) t.emplace_back(dofs[r], dofs[c], mat[2 * r + c]);
  };
  add(a.tmt, m);
  add(a.tkt, k);
  if (deck) {
    if (a.deck_tmt.size() <= *deck) a.deck_tmt.resize(*deck + 1), a.deck_tkt.resize(*deck + 1);
    add(a.deck_tmt[*deck], m);
    add(a.deck_tkt[*deck], k);
  }
}

// The deck's consistent mass and stiffness, and the elastic supports' springs.
void add_bridge(const BeamMesh& bridge, const std::vector<BridgeSupport>& supports, const std::vector<int>& support_node,
                const std::vector<DeckExtent>& decks, Assembly& a) {
  if (decks.size() > 1) a.deck_tmb.resize(decks.size()), a.deck_tkb.resize(decks.size());
  std::size_t d = 0;
  for (int e = 0; e < bridge.n_elements(); ++e) {
    if (bridge.is_joint(e)) {  // no stiffness, no mass: the decks meet only through the track
      ++d;
      continue;
    }
    const double h = bridge.node_x[e + 1] - bridge.node_x[e];
    const auto dofs = bridge.element_dofs(e);
    add_element(a.tmb, dofs, beam_element_consistent_mass(bridge.mu[e], h));
    add_element(a.tkb, dofs, beam_element_stiffness(bridge.EI[e], h));
    if (decks.size() > 1) {  // each deck's own, for its own Rayleigh damping
      add_element(a.deck_tmb[d], dofs, beam_element_consistent_mass(bridge.mu[e], h));
      add_element(a.deck_tkb[d], dofs, beam_element_stiffness(bridge.EI[e], h));
    }
    if (bridge.has_twist()) add_torsion_element(bridge, e, h, decks.size() > 1 ? &d : nullptr, a);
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
    // A deck with torsion (issue 40): on the loaded track's line, w + e·φ.
    const Terminal below = rec.on_bridge ? Terminal::from(beam_field_at(bridge, x, BeamField::displacement),
                                                          twist_at(bridge, x, bridge.eccentricity_m))
                                         : Terminal::ground();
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
  // The bare deck's bending modes, which its torsion (uncoupled without a track) would crowd out.
  bare_in.GJ_Nm2.clear();
  bare_in.torsional_inertia_kgm2_per_m.clear();
  bare_in.track_eccentricity_m.clear();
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
// the assembled structure's bridge-dominated modes: φᵀ(α M_B + β K_B)φ = 2ζω with φᵀMφ = 1. With torsion
// (issue 40) M_B and K_B hold the deck's twist too (C_B damps it alike), the modes being the bending ones:
// those with most energy in the deck's bending mass M_bending.
RayleighFit fit_rayleigh(const SparseMatrix& K, const SparseMatrix& M, const SparseMatrix& M_bending,
                         const SparseMatrix& M_bridge, const SparseMatrix& K_bridge, const BridgeInput& bridge_in,
                         bool has_track) {
  RayleighFit fit;
  fit.target_ratio = bridge_in.damping_ratio;
  const int mi = bridge_in.rayleigh_mode_i, mj = bridge_in.rayleigh_mode_j;
  if (mi < 1 || mj <= mi)
    throw FieldError("bridge", "/rayleigh_modes",
                     "found [" + std::to_string(mi) + ", " + std::to_string(mj) + "], expected two modes 1 <= i < j");
  if (!(bridge_in.damping_ratio > 0.0)) return fit;
  const std::vector<ModeTarget> targets = bridge_dominated_modes(K, M, M_bending, bridge_in, has_track);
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

// A viaduct's decks are beams of their own: each must stand on its supports (a deck without any falls,
// one with a single bearing and no clamp turns about it).
void check_each_deck_supported(const std::vector<DeckExtent>& decks, const std::vector<BridgeSupport>& supports,
                               double node_tol) {
  for (std::size_t d = 0; d < decks.size(); ++d) {
    int vertical = 0, rotational = 0;
    for (const BridgeSupport& sup : supports)
      if (sup.x_m >= decks[d].x_begin_m - node_tol && sup.x_m <= decks[d].x_end_m + node_tol) {
        vertical += sup.vertical.kind != SupportStiffness::Kind::free;
        rotational += sup.rotational.kind != SupportStiffness::Kind::free;
      }
    if (vertical >= 2 || (vertical >= 1 && rotational >= 1)) continue;
    throw FieldError("bridge", "/decks/" + std::to_string(d) + "/supports",
                     "found " + std::to_string(vertical) + " vertical and " + std::to_string(rotational) +
                         " rotational restraint(s) on deck " + std::to_string(d + 1) +
                         ": a mechanism, expected at least two vertical supports or one clamped support");
  }
}

bool same_stiffness(const SupportStiffness& a, const SupportStiffness& b) { return a.kind == b.kind && a.value == b.value; }

bool same_deck(const BridgeInput& a, const BridgeInput& b) {
  if (a.spans_m != b.spans_m || a.EI_Nm2 != b.EI_Nm2 || a.mass_kg_per_m != b.mass_kg_per_m ||
      a.supports.size() != b.supports.size() || a.segments.size() != b.segments.size() || a.GJ_Nm2 != b.GJ_Nm2 ||
      a.torsional_inertia_kgm2_per_m != b.torsional_inertia_kgm2_per_m || a.damping_ratio != b.damping_ratio)
    return false;
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    if (a.segments[s].size() != b.segments[s].size()) return false;
    for (std::size_t k = 0; k < a.segments[s].size(); ++k)
      if (a.segments[s][k].length_m != b.segments[s][k].length_m || a.segments[s][k].EI_Nm2 != b.segments[s][k].EI_Nm2 ||
          a.segments[s][k].mass_kg_per_m != b.segments[s][k].mass_kg_per_m)
        return false;
  }
  for (std::size_t k = 0; k < a.supports.size(); ++k)
    if (a.supports[k].x_m != b.supports[k].x_m || !same_stiffness(a.supports[k].vertical, b.supports[k].vertical) ||
        !same_stiffness(a.supports[k].rotational, b.supports[k].rotational))
      return false;
  return true;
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
  s.decks_ = deck_extents(bridge_in);
  if (!bridge_in.deck_damping_ratio.empty() && bridge_in.deck_damping_ratio.size() != s.decks_.size())
    throw FieldError("bridge", "/decks",
                     "found " + std::to_string(bridge_in.deck_damping_ratio.size()) + " damping ratios, expected one per deck (" +
                         std::to_string(s.decks_.size()) + ")");
  if (track && s.decks_.size() > 1 && !(bridge_in.joint_gap_m < track->sleeper_spacing_m))
    throw FieldError("bridge", "/joint_gap_m",
                     "found " + format_number(bridge_in.joint_gap_m) + " m, expected less than the track's sleeper spacing (" +
                         format_number(track->sleeper_spacing_m) +
                         " m): the model rests a sleeper over a joint on both deck ends through its ballast, which holds "
                         "while no more than one sleeper lies over the gap");
  // DOFs: the rail's first, then the deck's, then each sleeper's and ballast's.
  if (track) s.rail_ = rail_mesh(*track, L, a);
  s.bridge_ = bridge_mesh(bridge_in, s.decks_);
  add_torsion_properties(bridge_in, s.bridge_);
  const std::vector<int> support_node = number_bridge_dofs(bridge_in, supports, node_tol, s.bridge_, a);
  if (s.decks_.size() > 1) check_each_deck_supported(s.decks_, supports, node_tol);
  s.supports_ = supports;
  s.support_node_ = support_node;
  add_bridge(s.bridge_, supports, support_node, s.decks_, a);
  if (track) {
    const double transition = checked_end_transition_m(*track, node_tol);
    s.end_transition_m_ = std::max(0.0, transition);
    s.sleepers_ = add_track(*track, s.rail_, s.bridge_, L, transition, node_tol, a);
  }

  s.n_dofs_ = a.next;
  const int n = s.n_dofs_;
  s.M_bridge_ = to_sparse(n, a.tmb);
  SparseMatrix K_bridge = to_sparse(n, a.tkb);
  s.M_ = to_sparse(n, a.tm) + s.M_bridge_;
  s.K_ = to_sparse(n, a.tk) + K_bridge;
  // Torsion (issue 40): the twist's M and K join the structure's and, for Rayleigh damping, the deck's
  // (a planar deck takes none of these lines: its matrices are those of before).
  SparseMatrix M_deck = s.M_bridge_;
  if (s.bridge_.has_twist()) {
    s.M_twist_ = to_sparse(n, a.tmt);
    const SparseMatrix K_twist = to_sparse(n, a.tkt);
    s.M_ += s.M_twist_;
    s.K_ += K_twist;
    M_deck += s.M_twist_;
    K_bridge += K_twist;
  }
  const SparseMatrix C_track = to_sparse(n, a.tc);
  if (s.decks_.size() == 1) {
    s.rayleigh_ = fit_rayleigh(s.K_, s.M_, s.M_bridge_, M_deck, K_bridge, bridge_in, s.has_track_);
    s.deck_rayleigh_ = {s.rayleigh_};
    s.C_ = C_track + s.rayleigh_.alpha_per_s * M_deck + s.rayleigh_.beta_s * K_bridge;
  } else {
    // A viaduct: each deck's α, β fitted on it as the single-deck bridge it would be under the same track
    // (the chain's modes come in near-equal groups, one per deck, on which one fit is ill-posed), then
    // C_B = Σ (α_d M_Bd + β_d K_Bd). Decks alike share one fit.
    std::vector<BridgeInput> alone;
    s.C_ = C_track;
    for (int d = 0; d < static_cast<int>(s.decks_.size()); ++d) {
      alone.push_back(deck_alone(bridge_in, d));
      std::size_t same = 0;
      while (same < alone.size() - 1 && !same_deck(alone[same], alone.back())) ++same;
      s.deck_rayleigh_.push_back(same < alone.size() - 1 ? s.deck_rayleigh_[same]
                                                         : StructureModel::build(alone.back(), track).rayleigh());
      const RayleighFit& f = s.deck_rayleigh_.back();
      s.C_ += f.alpha_per_s * to_sparse(n, a.deck_tmb[static_cast<std::size_t>(d)]) +
              f.beta_s * to_sparse(n, a.deck_tkb[static_cast<std::size_t>(d)]);
      if (static_cast<std::size_t>(d) < a.deck_tmt.size())  // its torsion (issue 40), damped alike
        s.C_ += f.alpha_per_s * to_sparse(n, a.deck_tmt[static_cast<std::size_t>(d)]) +
                f.beta_s * to_sparse(n, a.deck_tkt[static_cast<std::size_t>(d)]);
    }
    s.rayleigh_ = s.deck_rayleigh_.front();
  }
  s.C_.makeCompressed();
  return s;
}

int StructureModel::deck_at(double x_m) const {
  const double tol = 1e-9 * std::max(1.0, bridge_.x_end());
  for (std::size_t d = 0; d < decks_.size(); ++d)
    if (x_m >= decks_[d].x_begin_m - tol && x_m <= decks_[d].x_end_m + tol) return static_cast<int>(d);
  return -1;
}

namespace {
double element_shear(const BeamMesh& beam, int e, const Vector& q) {
  const double h = beam.node_x[e + 1] - beam.node_x[e];
  // w''' of the cubic: (12 w1 + 6h θ1 − 12 w2 + 6h θ2) / h³
  const std::array<double, 4> dddN{12 / (h * h * h), 6 / (h * h), -12 / (h * h * h), 6 / (h * h)};
  const auto dofs = beam.element_dofs(e);
  double c = 0.0;
  for (int i = 0; i < 4; ++i)
    if (dofs[i] >= 0) c += dddN[i] * q[dofs[i]];
  return beam.EI[e] * c;
}
double dof_value(const Vector& q, int dof) { return dof >= 0 ? q[dof] : 0.0; }
}  // namespace

double StructureModel::bridge_shear(const Vector& q, double x_m, bool from_left) const {
  const double tol = 1e-9 * std::max(1.0, bridge_.x_end());
  const int node = bridge_.node_at(x_m, tol);
  int e = 0;
  if (node >= 0) {
    e = from_left ? node - 1 : node;
    e = std::clamp(e, 0, bridge_.n_elements() - 1);
  } else {
    double xi = 0.0;
    e = bridge_.element_at(x_m, &xi);
  }
  if (bridge_.is_joint(e)) return 0.0;  // nothing is carried across a joint
  return element_shear(bridge_, e, q);
}

std::vector<double> StructureModel::support_reactions(const Vector& q, const std::vector<DeckLoad>& loads) const {
  std::vector<double> r;
  for (std::size_t k = 0; k < supports_.size(); ++k) {
    const int node = support_node_[k];
    if (supports_[k].vertical.kind == SupportStiffness::Kind::elastic) {
      r.push_back(-supports_[k].vertical.value * dof_value(q, bridge_.w_dof[node]));
      continue;
    }
    if (supports_[k].vertical.kind == SupportStiffness::Kind::free) {
      r.push_back(0.0);
      continue;
    }
    // Rigid: the w row of K_e·u_e of the deck elements at the node (the force the deck needs there) less
    // the loads' consistent share at the removed DOF (what the support takes straight from the load).
    double force = 0.0;
    for (int e : {node - 1, node}) {
      if (e < 0 || e >= bridge_.n_elements() || bridge_.is_joint(e)) continue;
      const double h = bridge_.node_x[e + 1] - bridge_.node_x[e];
      const ElementMatrix ke = beam_element_stiffness(bridge_.EI[e], h);
      const auto dofs = bridge_.element_dofs(e);
      const int row = e == node ? 0 : 2;
      for (int c = 0; c < 4; ++c) force += ke[4 * row + c] * dof_value(q, dofs[c]);
    }
    for (const DeckLoad& p : loads) {
      if (!bridge_.contains(p.x_m)) continue;
      double xi = 0.0;
      const int e = bridge_.element_at(p.x_m, &xi);
      const DofCombination nw = beam_field_at(bridge_, p.x_m, BeamField::displacement);
      if (e == node) force += p.load_N * nw.weight[0];
      if (e + 1 == node) force += p.load_N * nw.weight[2];
    }
    // With a track the loads reach the deck through the sub-ballast (or the under-sleeper pads): the
    // share of those springs' forces at the removed DOF goes straight to the support too.
    if (has_track_)
      for (const SleeperRecord& sl : sleepers_) {
        if (!sl.on_bridge) continue;
        double xi = 0.0;
        const int e = bridge_.element_at(sl.x_m, &xi);
        if (e != node && e + 1 != node) continue;
        const DofCombination below = beam_field_at(bridge_, sl.x_m, BeamField::displacement);
        const bool ballast = sl.ballast_dof >= 0;
        const double k = ballast ? track_input_->subballast_stiffness_N_per_m : track_input_->under_sleeper_pad_stiffness_N_per_m;
        const double above = q[ballast ? sl.ballast_dof : sl.sleeper_dof];
        double deck = below.evaluate(q);
        if (bridge_.has_twist()) deck += twist_at(bridge_, sl.x_m, bridge_.eccentricity_m).evaluate(q);  // issue 40
        force -= k * (above - deck) * below.weight[e == node ? 0 : 2];
      }
    r.push_back(force);
  }
  return r;
}

namespace {
// h ∫₀^ξ N_j(t) dt of the Hermite shapes (w₁, θ₁, w₂, θ₂): the element's mass share over [x₁, x₁ + ξh].
std::array<double, 4> hermite_integral(double xi, double h) {
  const double x2 = xi * xi, x3 = x2 * xi, x4 = x3 * xi;
  return {h * (xi - x3 + x4 / 2), h * h * (x2 / 2 - 2 * x3 / 3 + x4 / 4), h * (x3 - x4 / 2), h * h * (x4 / 4 - x3 / 3)};
}
double end_weight(const LocatedLoad& l, const DeckForceProbe::LoadTerm& t) {
  return (t.node == 0 ? l.N0 : l.N2) - (l.xi < t.step_xi ? 1.0 : 0.0);
}
}  // namespace

LocatedLoad locate_load(const BeamMesh& deck, double x_m, double load_N) {
  LocatedLoad l;
  l.load_N = load_N;
  if (!deck.contains(x_m)) return l;
  l.element = deck.element_at(x_m, &l.xi);
  const double xi = l.xi, x2 = xi * xi, x3 = x2 * xi;
  if (deck.is_joint(l.element)) l.N0 = 1 - xi, l.N2 = xi;  // shared linearly over a joint gap (beam_field_at)
  else l.N0 = 1 - 3 * x2 + 2 * x3, l.N2 = 3 * x2 - 2 * x3;
  return l;
}

double load_share(const DeckForceProbe& probe, const std::vector<LocatedLoad>& loads) {
  double s = 0.0;
  for (const DeckForceProbe::LoadTerm& t : probe.loads)
    for (const LocatedLoad& l : loads)
      if (l.element == t.element) s += end_weight(l, t) * l.load_N;
  return s;
}

void StructureModel::add_element_end_force(DeckForceProbe& p, int e, int i, double step_xi) const {
  const auto dofs = bridge_.element_dofs(e);
  const double h = bridge_.node_x[e + 1] - bridge_.node_x[e];
  auto term = [&](int dof, double u, double v, double a) {
    if (dof >= 0 && (u != 0.0 || v != 0.0 || a != 0.0)) p.terms.push_back({dof, u, v, a});
  };
  if (!bridge_.is_joint(e)) {  // a joint gap has no stiffness or mass: only the loads over it reach the ends
    int d = 0;
    while (d + 1 < n_decks() && e >= decks_[static_cast<std::size_t>(d)].last_node) ++d;
    const RayleighFit& ray = deck_rayleigh_[static_cast<std::size_t>(d)];
    const ElementMatrix ke = beam_element_stiffness(bridge_.EI[e], h), me = beam_element_consistent_mass(bridge_.mu[e], h);
    const std::array<double, 4> part = step_xi > 0 ? hermite_integral(step_xi, h) : std::array<double, 4>{};
    for (int j = 0; j < 4; ++j) {
      const double m = me[4 * i + j] - bridge_.mu[e] * part[j];  // the inertia left of the section inside the element
      term(dofs[j], ke[4 * i + j], ray.beta_s * ke[4 * i + j] + ray.alpha_per_s * m, m);
    }
  }
  // A track's sub-ballast (or under-sleeper pads) pushes on the deck at each sleeper: a load P = −F_up of
  // the state, F_up = k (u_above − w_deck) + c (u̇_above − ẇ_deck), weighed as the point loads.
  if (has_track_)
    for (const SleeperRecord& sl : sleepers_) {
      if (!sl.on_bridge) continue;
      const LocatedLoad at = locate_load(bridge_, sl.x_m, 1.0);
      if (at.element != e) continue;
      const double w = end_weight(at, {e, i, step_xi});
      if (w == 0.0) continue;
      const bool ballast = sl.ballast_dof >= 0;
      const double k = ballast ? track_input_->subballast_stiffness_N_per_m : track_input_->under_sleeper_pad_stiffness_N_per_m;
      const double c = ballast ? track_input_->subballast_damping_Ns_per_m : track_input_->under_sleeper_pad_damping_Ns_per_m;
      term(ballast ? sl.ballast_dof : sl.sleeper_dof, -w * k, -w * c, 0.0);
      const DofCombination below = beam_field_at(bridge_, sl.x_m, BeamField::displacement);
      for (int j = 0; j < 4; ++j) term(below.dof[j], w * k * below.weight[j], w * c * below.weight[j], 0.0);
      if (bridge_.has_twist()) {  // issue 40: the track's line is w + e·φ
        const TwistCombination tw = twist_at(bridge_, sl.x_m, bridge_.eccentricity_m);
        for (int j = 0; j < 2; ++j) term(tw.dof[j], w * k * tw.weight[j], w * c * tw.weight[j], 0.0);
      }
    }
  p.loads.push_back({e, i, step_xi});
}

DeckForceProbe StructureModel::shear_probe(double x_m, bool from_left) const {
  const double tol = 1e-9 * std::max(1.0, bridge_.x_end());
  if (x_m < bridge_.x_begin() - tol || x_m > bridge_.x_end() + tol)
    throw std::invalid_argument("shear_probe: x = " + format_number(x_m) + " m is off the bridge");
  DeckForceProbe p;
  const int node = bridge_.node_at(x_m, tol);
  int e = 0;
  double xi = 0.0;
  if (node >= 0) {
    e = from_left ? node - 1 : node;
    xi = from_left ? 1.0 : 0.0;
  } else {
    e = bridge_.element_at(x_m, &xi);
  }
  if (e < 0 || e >= bridge_.n_elements() || bridge_.is_joint(e)) return p;  // nothing is carried across a joint
  add_element_end_force(p, e, 0, xi);
  return p;
}

DeckForceProbe StructureModel::reaction_probe(int k) const {
  const BridgeSupport& s = supports_.at(static_cast<std::size_t>(k));
  const int node = support_node_[static_cast<std::size_t>(k)];
  DeckForceProbe p;
  if (s.vertical.kind == SupportStiffness::Kind::elastic) p.terms.push_back({bridge_.w_dof[node], -s.vertical.value, 0.0, 0.0});
  if (s.vertical.kind != SupportStiffness::Kind::rigid) return p;
  if (node > 0) add_element_end_force(p, node - 1, 2, 0.0);
  if (node < bridge_.n_elements()) add_element_end_force(p, node, 0, 0.0);
  return p;
}

std::vector<DeckEnds> StructureModel::deck_ends(const Vector& q) const {
  std::vector<DeckEnds> ends;
  for (const DeckExtent& d : decks_)
    ends.push_back({dof_value(q, bridge_.w_dof[d.first_node]), dof_value(q, bridge_.theta_dof[d.first_node]),
                    dof_value(q, bridge_.w_dof[d.last_node]), dof_value(q, bridge_.theta_dof[d.last_node])});
  return ends;
}

std::vector<JointState> StructureModel::joint_states(const Vector& q) const {
  const std::vector<DeckEnds> ends = deck_ends(q);
  std::vector<JointState> joints;
  for (std::size_t d = 0; d + 1 < decks_.size(); ++d)
    joints.push_back({static_cast<int>(d), decks_[d].x_end_m, decks_[d + 1].x_begin_m,
                      ends[d].theta_end_rad - ends[d + 1].theta_begin_rad, ends[d + 1].w_begin_m - ends[d].w_end_m});
  return joints;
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
  if (node > 0 && node < bridge_.n_nodes() - 1) {
    if (bridge_.is_joint(node)) return element_curvature(node - 1, 1.0);  // a deck's last node: its side alone
    if (bridge_.is_joint(node - 1)) return element_curvature(node, 0.0);  // a deck's first node
    return 0.5 * (element_curvature(node - 1, 1.0) + element_curvature(node, 0.0));
  }
  double xi = 0.0;
  const int e = bridge_.element_at(x_m, &xi);
  return element_curvature(e, xi);
}

std::vector<BridgeSupport> supports_of(const BridgeInput& b) {
  if (!b.supports.empty()) return b.supports;
  if (b.deck_spans.size() > 1) {  // a viaduct: every span end of every deck
    std::vector<BridgeSupport> supports;
    for (const DeckExtent& d : deck_extents(b)) {
      double x = d.x_begin_m;
      supports.push_back({x, SupportStiffness::rigid(), SupportStiffness::free()});
      for (int k = 0; k < d.n_spans; ++k) {
        x += b.spans_m[static_cast<std::size_t>(d.first_span + k)];
        supports.push_back({x, SupportStiffness::rigid(), SupportStiffness::free()});
      }
    }
    return supports;
  }
  std::vector<BridgeSupport> supports{{0.0, SupportStiffness::rigid(), SupportStiffness::free()}};
  double x = 0.0;
  for (double span : b.spans_m) {
    x += span;
    supports.push_back({x, SupportStiffness::rigid(), SupportStiffness::free()});
  }
  return supports;
}

}  // namespace viaduct
