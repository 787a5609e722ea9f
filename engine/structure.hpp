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

  // Mass matrix of the bridge beam alone (zero elsewhere): used to tell bridge-dominated modes apart.
  const SparseMatrix& bridge_mass() const { return M_bridge_; }

  // Bending moment M = EI·w'' at a bridge section (sagging positive); at a node the mean of both sides.
  double bridge_moment(const Vector& q, double x_m) const { return bridge_moment(q.data(), 1, x_m); }
  // The same of a state whose entry p is q[p · stride] (one column of interleaved states).
  double bridge_moment(const double* q, int stride, double x_m) const;

 private:
  int n_dofs_ = 0;
  bool has_track_ = false;
  BeamMesh bridge_, rail_;
  std::vector<SleeperRecord> sleepers_;
  SparseMatrix M_, C_, K_, M_bridge_;
  RayleighFit rayleigh_;
  double end_transition_m_ = 0.0;
  BridgeInput bridge_input_;
  std::optional<TrackInput> track_input_;
};

// Mesh of the bridge beam: spans divided into whole elements of element_m.
std::vector<double> bridge_node_positions(const BridgeInput& bridge);
// The bridge's supports: as given, or by default rigid vertical, free rotation at every span end
// (simply supported / continuous).
std::vector<BridgeSupport> supports_of(const BridgeInput& b);

}  // namespace viaduct
