#pragma once
// One MODEL.json passage, whatever its kind: moving forces from `axles`, a train's static axle loads as
// moving forces (`"interaction": false`), or the coupled train–track–bridge solution. One switch on one
// model (issue 3): the structure is the same in all three.

#include <string>
#include <vector>

#include "engine/coupled_passage.hpp"
#include "engine/passage.hpp"

namespace viaduct {

PassageResult simulate_passage(const StructureModel& structure, const PassageInput& input, bool keep_history = true);

// Warnings about the numerical model of a passage, for summary.json: (1) dt > 1/(10·f_cut), with
// f_cut = max(30 Hz, 1.5·n₀, n₃) the highest frequency the deck-acceleration check needs
// (EN 1990 A2.4.4.2.1(4)P) and ten steps per period (seed §2.6); (2) a bridge mesh with fewer than
// two elements per half-wave of the highest simply supported mode below f_cut; (3) with interaction, an
// approach shorter than one period of the slowest vehicle mode at the passage speed (its entry transient
// has not decayed when the train reaches the bridge); (4) a tensile contact force. The mesh and approach
// warnings name their JSON pointer ("/bridge/element_m = 2 m …"), the step's under `solver_pointer`
// (MODEL.json's /solver; a campaign names /interaction_solver for its interaction groups).
std::vector<std::string> passage_warnings(const StructureModel& structure, const PassageInput& input, const PassageResult& result,
                                          const std::string& solver_pointer = "/solver");

}  // namespace viaduct
