// Issue 41 (throughput): the post-run checks' reruns made together — in blocks like the case loop's cases,
// side by side on the run's threads, before the checks read them — give what each check gave when it made
// its own reruns one case at a time.
#include <catch2/catch.hpp>

#include <algorithm>

#include "campaigns/cases/cases.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/procedure/guards.hpp"
#include "campaigns/procedure/post_run.hpp"
#include "campaigns/procedure/summarise.hpp"
#include "helpers.hpp"

using namespace viaduct;
using namespace viaduct::campaigns;
using json = nlohmann::json;

// [slow]: 102 s under the sanitizers (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("The post-run reruns in blocks and side by side give each check's own reruns, for any thread count",
          "[campaigns][post_run][slow]") {
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const auto p = prepare(c);
  const std::vector<Case> cases = expand_cases(c);
  std::vector<const Case*> todo;
  for (const Case& k : cases) todo.push_back(&k);
  std::vector<CaseResult> results(cases.size());
  CHECK(run_case_loop(*p, todo, 2, [&](const std::vector<const Case*>& block, const std::vector<CaseResult>& r) {
          for (std::size_t k = 0; k < block.size(); ++k) results[static_cast<std::size_t>(block[k]->index)] = r[k];
        }).empty());
  const Summary before = summarise(*p, cases, results);

  // Cases of one train and speed rerun in one block, with their histories, as each alone.
  std::vector<Case> same_speed;
  for (const Case& k : cases)
    if (c.groups[static_cast<std::size_t>(k.group)].name == "ia" && std::abs(k.speed_m_per_s * 3.6 - 250) < 1e-9)
      same_speed.push_back(k);
  REQUIRE(same_speed.size() == 9);  // the smooth rail + 2 bands × 4 realisations
  std::vector<const Case*> ptrs;
  for (const Case& k : same_speed) ptrs.push_back(&k);
  CHECK(form_blocks(*p, ptrs, default_block_size).size() == 1);
  const std::vector<CaseResult> blocked = run_cases_in_blocks(*p, same_speed, true);
  REQUIRE(blocked.size() == same_speed.size());
  for (std::size_t k = 0; k < same_speed.size(); k += 4) {
    const CaseResult alone = run_case(*p, same_speed[k], true);
    CHECK(blocked[k].key == alone.key);
    CHECK(blocked[k].status == "ok");
    CHECK(blocked[k].metrics == alone.metrics);
    CHECK(!alone.history_csv.empty());
    CHECK(blocked[k].history_csv == alone.history_csv);
  }

  // The whole post-run procedure on one and on two threads: the same summary, the same governing histories.
  Summary one = before, two = before;
  const PostRunReruns r1 = post_run_reruns(one, *p, cases, results, 1);
  const PostRunReruns r2 = post_run_reruns(two, *p, cases, results, 2);
  post_run_checks(one, *p, cases, results, r1);
  post_run_checks(two, *p, cases, results, r2);
  CHECK(one.json.dump() == two.json.dump());
  REQUIRE(!r1.governing.empty());
  for (const auto& entry : r1.governing) {  // not a structured binding: clang 14 cannot capture one in a lambda
    const auto& key = entry.first;
    const auto& r = entry.second;
    CHECK(r.history_csv == r2.governing.at(key).history_csv);
    const auto k = std::find_if(cases.begin(), cases.end(), [&](const Case& x) { return x.key == key; });
    REQUIRE(k != cases.end());
    CHECK(r.metrics == run_case(*p, *k, true).metrics);
  }
  CHECK(one.json.contains("convergence"));

  // Each check judged on a rerun made beforehand reads as the check making its own, whatever the verdict's
  // value then (the earlier checks may have raised it).
  for (const double verdict_value : {0.1, 2.0})
    for (const double limit : {0.5, 3.5}) {
      const json d = damping_bracket_rerun(*p, cases, results);
      CHECK(damping_bracket_check(*p, cases, results, verdict_value, limit, &d) ==
            damping_bracket_check(*p, cases, results, verdict_value, limit));
      const json s = section_coverage_rerun(*p, cases, results);
      REQUIRE(s.is_object());
      CHECK(section_coverage_check(*p, cases, results, verdict_value, limit, &s) ==
            section_coverage_check(*p, cases, results, verdict_value, limit));
    }

  // The speed refinement planned for two checks and read for one of them (the other no longer passing) is
  // that one's own search; read for both, it is the search of both.
  double top = 0.0;
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (const auto v = checked_peak(*p, cases[i], results[i], "deck_acceleration")) top = std::max(top, *v);
  REQUIRE(top > 0);
  const RefinedCheck deck{"deck_acceleration", top, 0.9 * top}, comfort{"passenger_comfort", 1.0, 0.1};
  SpeedRefinement both(*p, cases, results, {deck, comfort});
  REQUIRE(both.n_searches() > 0);
  for (int t = 0; t < both.n_searches(); ++t) both.search(t);
  const json deck_only = both.result({deck});
  REQUIRE(deck_only.is_object());
  CHECK(deck_only == speed_refinement_check(*p, cases, results, {deck}, 1));
  CHECK(both.result({deck, comfort}) == speed_refinement_check(*p, cases, results, {deck, comfort}, 2));
  const RefinedCheck raised{"deck_acceleration", top, top};  // the verdict's value raised by an earlier check
  CHECK(both.result({raised}) == speed_refinement_check(*p, cases, results, {raised}, 1));
}
