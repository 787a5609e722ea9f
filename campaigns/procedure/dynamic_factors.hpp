#pragma once
// EN 1991-2 6.4.6.5: the dynamic factors φ'dyn against speed (summary.json "dynamic_factors") and the
// Eq. (6.15) comparisons they feed — for a modal group from its stored cases' envelope, for an FE group
// from its cells and each train's static FE peaks.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/cases/cases.hpp"
#include "eurocode/checks.hpp"

namespace viaduct::campaigns {

// The modal design checks' settings from the campaign's checks (deck, LΦ, maintenance, α, limits).
eurocode::DesignCheckInput design_check_input(const Campaign& campaign);
// A viaduct's deck d (0-based, issue 39): the same with L_Φ its own longest span (its Φ, EN 1991-2 6.4.5.2).
eurocode::DesignCheckInput deck_check_input(const Campaign& campaign, int d);

// φ'dyn = max|y_dyn|/y_stat − 1 per train and section against speed, from a modal envelope.
nlohmann::json dynamic_factors_json(const std::string& group, const eurocode::EnvelopeResult& env);
// Issue 39 item 3: a train's reactions at one support, static and per speed (NaN: no case), and their
// φ'dyn (summary.json dynamic_factors[].trains[].supports).
struct SupportDynamics {
  int support = 0;
  double x_m = 0.0, static_max_N = 0.0, static_min_N = 0.0;
  std::vector<double> dynamic_max, dynamic_min;
};
nlohmann::json supports_dynamic_factors_json(const std::vector<SupportDynamics>& supports);
// A modal group's envelope from its stored cases (the case loop solved them; aggregation only reads).
eurocode::EnvelopeResult stored_modal_envelope(const Prepared& p, const std::vector<Case>& cases,
                                               const std::vector<const CaseResult*>& by_index, int gi,
                                               const eurocode::EnvelopeOptions& eo);
// The same over a basis of its own (a viaduct's deck alone, issue 39): the cases' metrics stored at
// stored_sections_m (x along the line), read as eo.run.sections_m (the same sections on the basis's beam);
// with_supports: the reactions too, the basis's support k read from the cases' support stored_supports[k]
// (the chain's supports_of index; empty: k itself).
eurocode::EnvelopeResult stored_modal_envelope(const Prepared& p, const std::vector<Case>& cases,
                                               const std::vector<const CaseResult*>& by_index, int gi,
                                               const eurocode::EnvelopeOptions& eo, const eurocode::ModalBasis& basis,
                                               const std::vector<double>& stored_sections_m, bool with_supports = false,
                                               const std::vector<int>& stored_supports = {});
// An FE group's dynamic factors per train, section and speed, and its Eq. (6.15) verdicts (status info).
nlohmann::json fe_dynamic_factors_json(const Prepared& p, std::size_t gi, const nlohmann::json& cells,
                                       std::vector<eurocode::Verdict>& verdicts);

}  // namespace viaduct::campaigns
