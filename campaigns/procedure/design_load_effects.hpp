#pragma once
// EN 1991-2 6.4.6.5(3) Eq. (6.15), the design load effects per deck section (issue 39 item 3): summary.json
// "design_load_effects". At every section of a deck the static load models × α × Φ (LM71; SW/0 on a
// continuous deck; SW/2 where checks.heavy_traffic names it: EN 1991-2 6.3) and the trains'
// (1 + φ'dyn + φ''/2)·S_train from the groups' dynamic factors; the design value is the greater (Eq. 6.15:
// it selects the governing effect, no pass/fail: the verdicts' Eq. (6.15) entries stay "info"). The shear
// likewise, and at every support the reactions (and uplift) of the static models × α × Φ against the trains'
// (issue 39 item 3).

#include <nlohmann/json.hpp>

#include "campaigns/cases/cases.hpp"

namespace viaduct::campaigns {

// From the campaign's sections, its bare decks and summary.json's "dynamic_factors" (each entry with its
// n0_hz): the design moment, shear (issue 39 item 3) and reactions (max; min for uplift). Where no group
// recorded a dynamic value with a static reference the static models' side is given and the design value
// is null with the reason. A viaduct's deck: its own sections and supports, L_Φ and n0 (the entries'
// deck_n0_hz) for the moment, the shear and the reactions.
nlohmann::json design_load_effects_json(const Prepared& p, const nlohmann::json& dynamic_factors);

// Issue 39 item 3: the trains' side of Eq. (6.15) for |V| at the section x and for the reaction of the support
// at x (its max, or with `smallest` its min where a train's static reaction is an uplift), from
// "dynamic_factors" (phi_dyn_V, phi_dyn_R_max / _min); null where no nominal group has one. A viaduct's deck
// (deck ≥ 0, 0-based) takes φ'' with its own n0 (the entries' deck_n0_hz[deck]); its sections and supports are
// matched by x along the line. deck −1: a single deck (the entries' n0_hz).
nlohmann::json train_design_shear(const Campaign& c, const nlohmann::json& dynamic_factors, double x, double L_phi,
                                  int deck = -1);
nlohmann::json train_design_reaction(const Campaign& c, const nlohmann::json& dynamic_factors, double x, double L_phi,
                                     bool smallest, int deck = -1);

}  // namespace viaduct::campaigns
