#pragma once
// The statistics of a run: the per-case rows reduced, always in case order (style.md rule 6), so any thread
// count gives byte-identical summaries:
//   * per cell (group, train, band set, speed) over its realisations, per metric: mean, sample standard
//     deviation (n − 1; 0 for one realisation), min, max, the campaign's percentiles (linear interpolation
//     between order statistics, Hyndman & Fan type 7) and the checked statistic;
//   * envelopes over speed per (group, train, band set): the largest statistic and its speed;
//   * the governing case of the deck acceleration per train and overall (the cell, and the realisation
//     with the largest value in it), and of the passenger comfort;
//   * the uncertain runs' responses (summary.json "uncertainty").
// The verdicts are formed from this reduction by the EN procedure (campaigns/procedure/).

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "campaigns/cases/cases.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/statistics/estimators.hpp"

namespace viaduct::campaigns {

// percentile_sorted (campaigns/statistics/estimators.hpp): percentile p ∈ [0, 100] of sorted values (type 7).
// The statistic of values (realisation order).
double statistic_of(const std::vector<double>& values, const Statistic& s);

// A governing cell: the largest statistic of a metric over the cells, and the case that decides it.
struct Governing {
  double value = -std::numeric_limits<double>::infinity();
  int group = -1, train = -1, band = -1, speed = -1, case_index = -1;
  int contact_loss_cases = 0;  // realisations of the governing cell that lost contact
  std::string metric;
  bool found() const { return group >= 0; }
};

// What the reduction over cells gives the summary and the verdicts.
struct CellReduction {
  nlohmann::json cells = nlohmann::json::array();
  std::map<std::tuple<int, int, int>, nlohmann::json> envelopes;  // (group, train, band) → metric → {value, speed}
  std::vector<std::tuple<int, int, int>> envelope_order;
  std::vector<std::vector<Governing>> gov_train;  // [group][train]: the deck acceleration's governing cell
  Governing gov_all, comfort;
  std::vector<Governing> gov_deck;  // a viaduct (issue 39): the deck acceleration's governing cell per deck, by section x
  Governing twist;                  // a deck with torsion (issue 40): the dynamic deck twist's governing cell (FE, interaction)
  bool comfort_columns = false;     // car-body accelerations exist (interaction), passenger or not
  std::vector<std::string> contact_loss;
  // Uncertain runs: [0] deck acceleration, [1] passenger comfort, per run (NaN: no value yet).
  std::vector<std::vector<double>> run_response;
  std::vector<bool> run_complete, run_contact_loss;
};

// "body_a_ms2@vehicle=3" → 3; −1 for any other metric.
int metric_vehicle(const std::string& name);
// A car-body column of a passenger vehicle (EN 1990 A2.4.4.3: b_v "in the coaches", fact sheet [Vs]).
bool passenger_column(const Prepared& p, const Case& k, const std::string& col);

// summary.json "screening" (EN 1991-2 6.4.4): Fig. 6.10 for the longest span and, with the line speed, the
// Fig. 6.9 answer, each deck of a viaduct alone; a deck with torsion's n_T read by Fig. 6.9 (issue 40).
nlohmann::json screening_json(const Prepared& p);

// results: stored rows, in case order (Store::load); by_index: the row of each case (null: not run).
// Writes summary.json's head (what ran, frequencies, limits, bounds, screening), "groups", "cells",
// "envelopes", "governing", "uncertainty" and "contact_loss_cases" into j, and returns the reduction the
// verdicts are formed from. Solves nothing again.
CellReduction aggregate_cells(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                              const std::vector<const CaseResult*>& by_index, bool complete, int n_failed, nlohmann::json& j);

}  // namespace viaduct::campaigns
