// A viaduct's modal basis (issue 39): the modal solver runs each deck alone (modal_solver.hpp
// build_deck_modal_basis).

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "eurocode/modal_solver.hpp"

namespace viaduct::eurocode {

ModalBasis build_deck_modal_basis(const StructureModel& model, const ModalBasisOptions& o) {
  if (model.n_decks() < 2) return build_modal_basis(model, o);
  if (model.has_track())
    throw std::invalid_argument("build_deck_modal_basis: the modal solver works on the bare bridge (no track)");
  struct Mode {
    double f, omega, zeta;
    Eigen::VectorXd shape;
    char torsional;  // issue 40: ModalBasis::torsional (0 on a planar deck)
  };
  std::vector<Mode> modes;
  ModalBasis b;
  b.n0_hz = std::numeric_limits<double>::infinity();
  const BeamMesh& chain = model.bridge_beam();
  for (int d = 0; d < model.n_decks(); ++d) {
    const StructureModel one = StructureModel::build(deck_alone(model.bridge_input(), d), std::nullopt);
    ModalBasisOptions own = o;  // the deck's own ζ (issue 39)
    if (!o.deck_damping_ratios.empty()) {
      if (o.deck_damping_ratios.size() != static_cast<std::size_t>(model.n_decks()))
        throw std::invalid_argument("build_deck_modal_basis: expected one damping ratio per deck");
      own.damping_ratio = o.deck_damping_ratios[static_cast<std::size_t>(d)];
    }
    const ModalBasis alone = build_modal_basis(one, own);
    b.n0_hz = std::min(b.n0_hz, alone.n0_hz);
    b.n3_hz = std::max(b.n3_hz, alone.n3_hz);
    b.cutoff_hz = std::max(b.cutoff_hz, alone.cutoff_hz);
    b.n3_torsion_hz = std::max(b.n3_torsion_hz, alone.n3_torsion_hz);
    // The deck's nodes are the chain's first_node … last_node, shifted by its start (bridge_node_positions).
    const DeckExtent& e = model.decks()[static_cast<std::size_t>(d)];
    const BeamMesh& beam = one.bridge_beam();
    if (static_cast<int>(beam.node_x.size()) != e.last_node - e.first_node + 1)
      throw std::logic_error("build_deck_modal_basis: deck " + std::to_string(d + 1) + " alone is meshed unlike in the chain");
    std::vector<std::pair<int, int>> dof;  // (deck alone, chain)
    for (std::size_t i = 0; i < beam.node_x.size(); ++i) {
      const std::size_t n = static_cast<std::size_t>(e.first_node) + i;
      for (const auto& [a, c] : {std::pair{beam.w_dof[i], chain.w_dof[n]}, std::pair{beam.theta_dof[i], chain.theta_dof[n]}}) {
        if ((a < 0) != (c < 0)) throw std::logic_error("build_deck_modal_basis: deck supports unlike in the chain");
        if (a >= 0) dof.emplace_back(a, c);
      }
      if (beam.has_twist() != chain.has_twist())
        throw std::logic_error("build_deck_modal_basis: deck torsion unlike in the chain");
      if (beam.has_twist()) {  // issue 40: the deck's twist DOFs
        const int a = beam.twist_dof[i], c = chain.twist_dof[n];
        if ((a < 0) != (c < 0)) throw std::logic_error("build_deck_modal_basis: deck fork supports unlike in the chain");
        if (a >= 0) dof.emplace_back(a, c);
      }
    }
    if (static_cast<int>(dof.size()) != one.n_dofs())
      throw std::logic_error("build_deck_modal_basis: deck " + std::to_string(d + 1) + " has DOFs off its beam");
    for (int k = 0; k < alone.n_modes(); ++k) {
      Mode m{alone.frequencies_hz[static_cast<std::size_t>(k)], alone.omega_rad_s[static_cast<std::size_t>(k)],
             alone.damping_ratios[static_cast<std::size_t>(k)], Eigen::VectorXd::Zero(model.n_dofs()),
             alone.torsional.empty() ? char{0} : alone.torsional[static_cast<std::size_t>(k)]};
      // The chain's M is the decks' blocks: φᵀMφ = 1 on the deck is φᵀMφ = 1 on the chain.
      for (const auto& [a, c] : dof) m.shape[c] = alone.shapes(a, k);
      modes.push_back(std::move(m));
    }
  }
  // Ascending, the decks in order where frequencies tie (equal decks).
  std::stable_sort(modes.begin(), modes.end(), [](const Mode& x, const Mode& y) { return x.f < y.f; });
  b.shapes.resize(model.n_dofs(), static_cast<Eigen::Index>(modes.size()));
  for (std::size_t k = 0; k < modes.size(); ++k) {
    b.frequencies_hz.push_back(modes[k].f);
    b.omega_rad_s.push_back(modes[k].omega);
    b.damping_ratios.push_back(modes[k].zeta);
    if (chain.has_twist()) b.torsional.push_back(modes[k].torsional);
    b.shapes.col(static_cast<Eigen::Index>(k)) = modes[k].shape;
  }
  if (o.n_modes) b.cutoff_hz = 0.0;
  b.beam = chain;
  b.model = &model;
  return b;
}

}  // namespace viaduct::eurocode
