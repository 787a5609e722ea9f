#pragma once
// Uncertain bridge, track and vehicle parameters (issue 23, docs/uncertainty.md).
//
// A campaign's "uncertain" section names numeric keys of the campaign by JSON pointer (/bridge/…,
// /track/…, /trains/<g>/trains/<t>/…), each with a distribution, and a number of samples drawn by a
// low-discrepancy design (scrambled Sobol' or Latin hypercube) from the campaign seed. Each sample run
// is the campaign with those keys set: it is parsed like any campaign (so every validation holds) and
// runs as groups of their own, "<group>@<run>" (the mechanism of the bridge bounds). The nominal groups
// still give the Eurocode verdicts; the runs give, per check, the probability of exceeding its limit with
// confidence intervals, the characteristic value with a bootstrap interval, their convergence with the
// sample count and, with "sensitivity", first-order and total Sobol' indices (pick-freeze design:
// A, B and A with column i from B, N (d + 2) runs).
//
// The response of a run to a check is what the verdict takes over the nominal groups, taken over the
// run's groups: the largest checked statistic (over the realisations of each cell) of any train, speed
// and section. With "irregularities": "join" run n sees realisation n of the rail only (one random
// rail per run, so that the probability covers rail and parameters together).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/statistics/sampling.hpp"

namespace viaduct::campaigns {

struct Campaign;
struct Prepared;
struct Case;
struct CaseResult;

struct UncertainParameter {
  std::string pointer;  // into the campaign as written: /bridge/…, /track/…, /trains/<g>/trains/<t>/…
  std::string name;     // short label (default: the pointer's last token)
  std::string law;      // "normal", "lognormal", "uniform" (truncated when lower/upper are given)
  Distribution distribution;
  std::string source;  // why this law (survey, literature, judgement)
};

// The role of a run in the pick-freeze design: A and B are independent base samples, AB[i] is A with
// parameter i taken from B (Saltelli 2002).
struct UncertainRun {
  enum class Role { A, B, AB };
  Role role = Role::A;
  int sample = 0;              // n < N
  int parameter = -1;          // i for AB
  std::string name;            // "u<n>" (A), "u<n>b" (B), "u<n>x<i>" (AB): the variant name in case keys
  std::vector<double> values;  // the parameters' values of this run
  int realisation = -1;        // "join": the rail realisation this run sees; -1 crossed (all)
};

// "adaptive" (Sobol' designs only): the runner runs initial_samples, then doubles the sample count until
// the estimate's interval is narrow enough or max_samples is reached (run/runner.cpp run_campaign_cli). A
// stage is the campaign with "samples" = its N: the first N points of a Sobol' design are those of any
// longer one, so each stage keeps the runs (and stored cases) of the one before.
struct AdaptiveSampling {
  bool enabled = false;
  std::string check = "deck_acceleration";             // or "passenger_comfort"
  std::string estimate = "probability_of_exceedance";  // its Wilson interval; or "characteristic" (bootstrap)
  double half_width = 0.0;                             // target half width of the interval
  int initial_samples = 16;
  int max_samples = 0;
};

struct UncertainSpec {
  std::vector<UncertainParameter> parameters;
  int samples = 0;  // N
  Design design = Design::sobol;
  std::uint64_t seed = 0;
  bool join = false;  // "irregularities": "join" (one rail realisation per run) or "cross" (every realisation)
  bool sensitivity = false;
  std::vector<std::vector<double>> correlation;  // normal-score correlation (Gaussian copula); empty: independent
  double confidence = 0.95;
  std::string characteristic = "p95";  // the statistic over the runs (checks.statistic's forms)
  int bootstrap = 1000;                // resamples of the bootstrap intervals
  AdaptiveSampling adaptive;
  std::vector<UncertainRun> runs;
  std::vector<std::string> notes;  // what a parameter does not reach (summary.json warnings)
  bool enabled() const { return !parameters.empty(); }
};

// Parses root["uncertain"] (pointer /uncertain) and draws the runs; the normalised section in norm.
// default_seed: the irregularities' seed.
UncertainSpec parse_uncertain(const nlohmann::json& root, std::uint64_t default_seed, nlohmann::json& norm);

// The campaign as written with run r's values set (the "uncertain" section removed). A pointer through a
// preset or library train, or a preset vehicle, addresses its inline form (model_file/model_json.hpp
// train_json), which replaces it in the copy; a missing last key is added (a default made explicit).
nlohmann::json campaign_of_run(const nlohmann::json& root, const UncertainSpec& spec, std::size_t r, const std::string& base_dir);

// Adds the runs to a parsed nominal campaign: each run parsed from campaign_of_run as a campaign of its
// own (an InputError names /uncertain/parameters and the run), its bridge and track a variant, its groups
// "<group>@<run name>". Called by parse_campaign.
void add_uncertain_runs(Campaign& c, const nlohmann::json& root, const std::string& base_dir);

}  // namespace viaduct::campaigns
