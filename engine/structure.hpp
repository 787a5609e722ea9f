#pragma once
// The assembled track–bridge structure: DOF numbering, sparse M, C, K (seed Eq. 4, the T and B blocks),
// and the evaluators that read bridge and rail fields from a state vector. Immutable once built.

#include <Eigen/Sparse>
#include <optional>
#include <vector>

#include "engine/beam.hpp"
#include "engine/model_input.hpp"

namespace viaduct {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, compressed
using Vector = Eigen::VectorXd;

// Rayleigh damping C_B = α·M_B + β·K_B on the bridge beam (seed §2.4), with α, β chosen so that the two
// named bridge-dominated modes of the assembled structure have exactly the target modal damping ratio
// ζ_k = φ_kᵀ C φ_k / (2 ω_k φ_kᵀ M φ_k). For a bare bridge this is the textbook fit
// ζ = α/(2ω) + βω/2 at ω_i, ω_j.
struct RayleighFit {
  double alpha_per_s = 0.0;
  double beta_s = 0.0;
  double frequency_i_hz = 0.0;
  double frequency_j_hz = 0.0;
  double target_ratio = 0.0;
};

struct SleeperRecord {
  double x_m;  // on the common x axis (0 = bridge's left end)
  int sleeper_dof;
  int ballast_dof;  // −1 where there is no ballast mass (unballasted deck)
  bool on_bridge;
};

// One deck of the line (a viaduct's, issue 39; a single-deck bridge has one): where it lies on the x axis
// and which of BridgeInput::spans_m it holds.
struct DeckExtent {
  double x_begin_m = 0.0;
  double x_end_m = 0.0;
  int first_span = 0;
  int n_spans = 0;
  int first_node = 0;  // its first and last node in the bridge mesh
  int last_node = 0;
};

// A vertical point load on the deck (downward positive), for the support reactions of a static state.
struct DeckLoad {
  double x_m = 0.0;
  double load_N = 0.0;
};

// The two deck ends at a joint in a state q (issue 39): the rotation between the decks θ₁ + θ₂ =
// θ_end(left deck) − θ_begin(right deck) (θ = w', positive when both decks sag towards the joint, the
// kink the track over it takes), and the step of the right deck's end over the left one's (EN 1991-2
// 6.5.4.5.2's deck-end vertical displacement relative to the neighbour).
struct JointState {
  int left_deck = 0;  // 0-based; the right deck is left_deck + 1
  double x_left_m = 0.0, x_right_m = 0.0;
  double rotation_rad = 0.0;
  double step_m = 0.0;  // w_begin(right) − w_end(left)
};

// A deck's ends in a state q: displacement w (m, up positive) and rotation θ = w' (rad) at its first and
// last node. At an abutment the embankment neither moves nor rotates: θ and w there are the deck's
// rotation and displacement relative to it.
struct DeckEnds {
  double w_begin_m = 0.0, theta_begin_rad = 0.0;
  double w_end_m = 0.0, theta_end_rad = 0.0;
};

// A force of the deck in a dynamic state by nodal equilibrium (issue 39 item 3): the shear V at a section
// or the vertical reaction R at a support as  Σ (k·u + c·u̇ + m·ü) over a few DOFs  plus the share of the
// point loads standing on the deck (downward positive). For an element e and its end node i the force the
// rest of the structure puts on it is  F_i = [K_e u + C_e u̇ + M_e ü]_i + Σ_loads P·N_i(ξ)  (C_e the deck's
// Rayleigh α M_e + β K_e; the sub-ballast or under-sleeper-pad springs and dashpots of a track enter as
// loads on the element); V(x₁⁺) = F_0, V(x₂⁻) = −F_2, inside the element V(x) = F_0 − ∫ μ(ü + α u̇) − Σ P
// left of x, and R = F_2 of the element on the left + F_0 of the one on the right. Why not EI·w''' of the
// cubic: it is constant over an element and misses the inertia, so it converges at O(h) and jumps at
// every node, where the consistent nodal forces converge with the displacements (exact statically:
// Hermite elements give exact nodal values) and hold the inertia and damping forces of the deck's mass.
struct DeckForceProbe {
  struct Term {
    int dof = -1;
    double u = 0.0, v = 0.0, a = 0.0;  // coefficients on displacement, velocity and acceleration
  };
  // A load at local xi of `element` weighs N_node(xi) (the joint-aware shape of beam_field_at), less 1
  // where xi < step_xi (a load left of a section inside the element; step_xi <= 0: none).
  struct LoadTerm {
    int element = -1;
    int node = 0;  // 0: the element's left end, 2: its right end
    double step_xi = 0.0;
  };
  std::vector<Term> terms;
  std::vector<LoadTerm> loads;
  bool empty() const { return terms.empty() && loads.empty(); }
  // The state's part (the loads apart); u, v, a read entry p with operator[] (NewmarkStateView's readers).
  template <class U, class Vel, class Acc>
  double evaluate(const U& u, const Vel& v, const Acc& a) const {
    double s = 0.0;
    for (const Term& t : terms) {
      s += t.u * u[t.dof] + t.a * a[t.dof];
      if (t.v != 0.0) s += t.v * v[t.dof];
    }
    return s;
  }
  template <class U>
  double evaluate_static(const U& u) const {
    double s = 0.0;
    for (const Term& t : terms) s += t.u * u[t.dof];
    return s;
  }
};

// A point load located on the deck mesh once per step, for every probe that reads it.
struct LocatedLoad {
  int element = -1;
  double xi = 0.0, N0 = 0.0, N2 = 0.0;  // the element's end weights (joint-aware)
  double load_N = 0.0;                  // downward positive
};
// A load off the deck gets element −1 (no probe reads it).
LocatedLoad locate_load(const BeamMesh& deck, double x_m, double load_N);
// The probe's share of the located loads.
double load_share(const DeckForceProbe& probe, const std::vector<LocatedLoad>& loads);

class StructureModel {
 public:
  // Validates what the JSON layer cannot (mesh fits, supports at nodes) and throws std::invalid_argument.
  static StructureModel build(const BridgeInput& bridge, const std::optional<TrackInput>& track);

  int n_dofs() const { return n_dofs_; }
  const SparseMatrix& mass() const { return M_; }
  const SparseMatrix& damping() const { return C_; }
  const SparseMatrix& stiffness() const { return K_; }

  bool has_track() const { return has_track_; }
  const BeamMesh& bridge_beam() const { return bridge_; }
  const BeamMesh& rail_beam() const { return rail_; }  // empty without a track
  // The beam the wheels run on: the rail with a track, the deck on a bare bridge.
  const BeamMesh& running_beam() const { return has_track_ ? rail_ : bridge_; }
  const std::vector<SleeperRecord>& sleepers() const { return sleepers_; }
  const RayleighFit& rayleigh() const { return rayleigh_; }
  // Length of the stiffened end transitions of the rail (0 without a track or without transitions):
  // numerical buffers where wheels come onto and leave the model; contact forces there are not reported.
  double end_transition_m() const { return end_transition_m_; }
  const BridgeInput& bridge_input() const { return bridge_input_; }
  const std::optional<TrackInput>& track_input() const { return track_input_; }

  // Mass matrix of the bridge beam alone (zero elsewhere): used to tell bridge-dominated modes apart. Its
  // bending alone: a deck's twist (issue 40) has deck_twist_mass().
  const SparseMatrix& bridge_mass() const { return M_bridge_; }
  // The deck's polar mass on its twist DOFs (issue 40); empty (0 × 0) without torsion.
  const SparseMatrix& deck_twist_mass() const { return M_twist_; }

  // Bending moment M = EI·w'' at a bridge section (sagging positive); at a node the mean of both sides
  // (the deck's side alone at a deck end next to a joint).
  double bridge_moment(const Vector& q, double x_m) const { return bridge_moment(q.data(), 1, x_m); }
  // The same of a state whose entry p is q[p · stride] (one column of interleaved states).
  double bridge_moment(const double* q, int stride, double x_m) const;

  // ---- A viaduct's decks (issue 39; one deck for a single-deck bridge) ----
  const std::vector<DeckExtent>& decks() const { return decks_; }
  int n_decks() const { return static_cast<int>(decks_.size()); }
  // The deck holding x (its ends included), or −1 in a joint gap or off the bridge.
  int deck_at(double x_m) const;
  // Each deck's own Rayleigh fit (a viaduct fits each deck as the single-deck bridge it would be under the
  // same track: one fit on the chain would meet n nearly equal frequencies); rayleigh() is the first's.
  const std::vector<RayleighFit>& deck_rayleigh() const { return deck_rayleigh_; }

  // ---- Static load effects of a state q (issue 39) ----
  // Shear force V = dM/dx = EI·w''' (N) at x: M sagging positive, so V > 0 where M rises along x (the
  // left part pushed up). Constant over an element (cubic w): exact between loads when the loads act at
  // nodes, as under a static point load at a node. At a node the element on the right, or on the left with
  // from_left; the jump of V at a support is its reaction.
  double bridge_shear(const Vector& q, double x_m, bool from_left = false) const;
  // The vertical force on the deck from each support (supports_of order; N, upward positive: negative is
  // uplift, the bearing pulling the deck down) in the static state q under the point loads `loads` (the
  // loads q answers): at a rigid support the nodal forces of its elements K_e·u_e less the share of the
  // loads the removed DOF carried, at an elastic one −k·w. Static only: inertia and damping forces of a
  // dynamic state are not in it.
  std::vector<double> support_reactions(const Vector& q, const std::vector<DeckLoad>& loads = {}) const;
  // Their dynamic forms (issue 39 item 3, DeckForceProbe): the shear at x on its left (from_left) or right
  // side (empty on a joint's side or beyond the deck's ends: nothing is carried there), the reaction of
  // support k (supports_of order; an elastic bearing's −k·w, a free one nothing).
  DeckForceProbe shear_probe(double x_m, bool from_left) const;
  DeckForceProbe reaction_probe(int support) const;
  const std::vector<BridgeSupport>& supports() const { return supports_; }
  std::vector<DeckEnds> deck_ends(const Vector& q) const;
  std::vector<JointState> joint_states(const Vector& q) const;

 private:
  // Adds F_i of deck element e (its end node i: 0 or 2) to p, the loads left of step_xi taken off.
  void add_element_end_force(DeckForceProbe& p, int e, int i, double step_xi) const;
  int n_dofs_ = 0;
  bool has_track_ = false;
  BeamMesh bridge_, rail_;
  std::vector<SleeperRecord> sleepers_;
  SparseMatrix M_, C_, K_, M_bridge_, M_twist_;
  RayleighFit rayleigh_;
  double end_transition_m_ = 0.0;
  BridgeInput bridge_input_;
  std::optional<TrackInput> track_input_;
  std::vector<DeckExtent> decks_;
  std::vector<RayleighFit> deck_rayleigh_;
  std::vector<BridgeSupport> supports_;
  std::vector<int> support_node_;
};

// Mesh of the bridge beam: spans divided into whole elements of element_m.
std::vector<double> bridge_node_positions(const BridgeInput& bridge);
// The bridge's supports: as given, or by default rigid vertical, free rotation at every span end
// (simply supported / continuous).
std::vector<BridgeSupport> supports_of(const BridgeInput& b);

// The shortest joint gap between two decks: two deck ends closer than this are one deck or a hinge,
// neither of which a viaduct's joint is (mesh nodes closer than this would be one node).
inline constexpr double min_joint_gap_m = 1e-3;
// The decks of a bridge along the line (first_node/last_node left 0), checked: deck_spans positive and
// adding up to the spans, and a joint gap of at least min_joint_gap_m between decks (FieldError).
std::vector<DeckExtent> deck_extents(const BridgeInput& b);
// Deck d alone as a single-deck bridge (x from its own start, its supports shifted), with its own damping
// ratio (damping_ratio_of_deck), the bridge's Rayleigh modes and mesh.
BridgeInput deck_alone(const BridgeInput& b, int d);

}  // namespace viaduct
