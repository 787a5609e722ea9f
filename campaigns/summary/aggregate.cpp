#include "campaigns/summary/aggregate.hpp"

#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/summary/uncertainty.hpp"
#include "engine/passage.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/structure.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/speed_range.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace viaduct::campaigns {

using json = nlohmann::json;

// "body_a_ms2@vehicle=3" → 3; −1 for any other metric.
int metric_vehicle(const std::string& name) {
  const MetricLocation m = parse_metric_name(name);
  return m.metric == metric_name::body_acceleration && m.vehicle ? *m.vehicle : -1;
}

// A car-body column of a passenger vehicle (EN 1990 A2.4.4.3: b_v "in the coaches", fact sheet [Vs]).
bool passenger_column(const Prepared& p, const Case& k, const std::string& col) {
  const int veh = metric_vehicle(col);
  const TrainModel* mb = p.multibody[k.group][k.train].get();
  return veh >= 0 && mb && mb->vehicles().at(static_cast<std::size_t>(veh)).role == VehicleRole::passenger;
}

double statistic_of(const std::vector<double>& values, const Statistic& s) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double x : values) sum += x;
  const double mean = sum / static_cast<double>(values.size());
  switch (s.kind) {
    case Statistic::Kind::mean: return mean;
    case Statistic::Kind::max: return *std::max_element(values.begin(), values.end());
    case Statistic::Kind::percentile: {
      std::vector<double> sorted = values;
      std::sort(sorted.begin(), sorted.end());
      return percentile_sorted(sorted, s.value);
    }
    case Statistic::Kind::mean_plus_k_std: {
      double ss = 0.0;
      for (double x : values) ss += (x - mean) * (x - mean);
      const double sd = values.size() > 1 ? std::sqrt(ss / static_cast<double>(values.size() - 1)) : 0.0;
      return mean + s.value * sd;
    }
  }
  return mean;
}

namespace {

struct Stats {
  int n = 0;
  double mean = 0, std = 0, min = 0, max = 0, statistic = 0;
  std::vector<double> percentiles;
  int argmax = -1;  // case index of the largest value
};

Stats stats_of(const std::vector<double>& v, const std::vector<int>& idx, const CheckSpec& checks) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;  // realisation order: the reduction order is fixed
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  s.min = v[0];
  s.max = v[0];
  s.argmax = idx[0];
  for (std::size_t k = 1; k < v.size(); ++k) {
    s.min = std::min(s.min, v[k]);
    if (v[k] > s.max) {  // ties keep the first realisation
      s.max = v[k];
      s.argmax = idx[k];
    }
  }
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (double p : checks.percentiles) s.percentiles.push_back(percentile_sorted(sorted, p));
  s.statistic = statistic_of(v, checks.statistic);
  return s;
}

// EN 1991-2 §6.4.4: where n0 lies on Figure 6.10 for the longest span, and the Figure 6.9 answer when the
// campaign gives the maximum line speed (the report reads both; it computes no result of its own).
// A deck with torsion (issue 40): its lowest torsional frequency n_T, which Fig. 6.9 reads too.
json screening_of(const Campaign& c, const BridgeInput& bridge, double n0_hz, std::optional<double> torsional_hz) {
  double span = 0.0;
  for (double L : bridge.spans_m) span = std::max(span, L);
  json s = {{"figure_6_10", eurocode::to_json(eurocode::assess_first_frequency(span, n0_hz))},
            {"continuous", bridge.spans_m.size() > 1}};
  if (torsional_hz) s["torsional_frequency_hz"] = *torsional_hz;
  if (!c.checks.line_speed_m_per_s) return s;
  s["line_speed_kmh"] = eurocode::speed_kmh(*c.checks.line_speed_m_per_s);
  eurocode::ScreeningInput in;
  in.span_m = span;
  in.n0_hz = n0_hz;
  in.max_line_speed_m_per_s = *c.checks.line_speed_m_per_s;
  in.continuous = bridge.spans_m.size() > 1;
  in.torsion_frequency_hz = torsional_hz;
  try {
    s["figure_6_9"] = eurocode::to_json(eurocode::dynamic_analysis_required(in));
  } catch (const std::invalid_argument& e) {
    s["figure_6_9"] = {{"error", e.what()}};
  }
  return s;
}

std::optional<double> torsional_hz_of(const StructureModel& m) {
  const std::optional<TorsionalMode> t = lowest_torsional_mode(m);
  return t ? std::optional<double>(t->frequency_hz) : std::nullopt;
}

}  // namespace

// n_T of a deck with torsion: the FE model as the first track loads it (the torsional_frequency verdict's), a
// viaduct's decks each alone and bare (the polar moment holds the track's, docs/campaign.md).
json screening_json(const Prepared& p) {
  const Campaign& c = *p.campaign;
  // A viaduct (issue 39): Fig. 6.10 and 6.9 per deck, each deck alone with its own longest span and n0 (with
  // the track's mass, as the single deck's), under "decks"; the chain's single n0 and span are no deck's.
  if (c.bridge.n_decks() > 1) {
    json decks = json::array();
    for (int d = 0; d < c.bridge.n_decks() && d < static_cast<int>(c.deck_n0_hz.size()); ++d) {
      const BridgeInput one = deck_alone(c.bridge, d);
      const std::optional<double> nT =
          one.has_torsion() ? torsional_hz_of(StructureModel::build(one, std::nullopt)) : std::optional<double>();
      json s = screening_of(c, one, c.deck_n0_hz[static_cast<std::size_t>(d)], nT);
      s["deck"] = d + 1;
      decks.push_back(std::move(s));
    }
    return {{"decks", decks}};
  }
  return screening_of(c, c.bridge, c.n0_hz, c.bridge.has_torsion() ? torsional_hz_of(p.fe_of(0)) : std::nullopt);
}

namespace {

// summary.json "uncertainty" (campaigns/file/uncertain.hpp): the runs' responses to the deck acceleration
// and (with car bodies recorded) the passenger comfort checks, against the same limits as the verdicts.
json uncertainty_of_runs(const Campaign& c, const std::vector<std::vector<double>>& response, const std::vector<bool>& complete,
                         const std::vector<bool>& contact_loss, bool comfort_columns) {
  UncertainResponses ur;
  ur.complete = complete;
  ur.contact_loss = contact_loss;
  const eurocode::Verdict deck = eurocode::check_deck_acceleration(0.0, c.checks.deck, std::nullopt, c.checks.limits);
  ur.ids.push_back("deck_acceleration");
  // Joined, each cell of a run holds one realisation: its value, not a statistic over realisations.
  const std::string over =
      c.uncertain.join ? "one rail realisation per run" : "statistic " + c.checks.statistic.name + " over realisations";
  ur.quantities.push_back("peak deck acceleration (a_filtered_ms2), " + over + ", largest over trains, speeds and sections");
  ur.limits.push_back(deck.limit);
  ur.limit_sources.push_back(deck.limit_source);
  ur.responses.push_back(response[0]);
  if (comfort_columns) {
    const auto lim = eurocode::comfort_limit(c.checks.comfort, c.checks.limits);
    ur.ids.push_back("passenger_comfort");
    ur.quantities.push_back("peak vertical car-body acceleration b_v (passenger vehicles), " + over);
    ur.limits.push_back(lim.value);
    ur.limit_sources.push_back(lim.source);
    ur.responses.push_back(response[1]);
  }
  return uncertainty_json(c, ur);
}

// summary.json's head: what ran (counts, the statistic), the bridge's frequencies, the limits, the
// bounds and the screening.
void summary_head(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results, bool complete,
                  int n_failed, json& j) {
  const Campaign& c = *p.campaign;
  j["schema"] = "viaduct-summary/1";
  j["campaign"] = c.name;
  j["campaign_hash"] = c.hash;
  j["complete"] = complete;
  j["n_cases"] = cases.size();
  j["n_finished"] = results.size();
  j["n_failed"] = n_failed;
  j["n_diverged"] = std::count_if(results.begin(), results.end(), [](const CaseResult& r) { return r.status == "diverged"; });
  j["statistic"] = c.checks.statistic.name;
  j["statistic_note"] =
      "checks use this statistic over the realisations of each (train, band, speed); default p95: EN 1990 4.1.2 takes "
      "characteristic values as 95 % fractiles, the max over R realisations grows with R and the mean is exceeded half "
      "the time";
  j["percentiles"] = c.checks.percentiles;
  j["bridge"] = {
      {"n0_hz", c.n0_hz},
      {"n3_hz", c.n3_hz},
      {"acceleration_cutoff_hz", p.acceleration_cutoff_hz},
      {"free_vibration_min_s", free_vibration_floor_s(c, 0)},  // every case runs at least this after its last axle
      {"bare_deck_n0_hz", c.bare_n0_hz},
      {"track_mass_on_deck_kg_per_m", c.track_mass_on_deck_kg_per_m},
      {"mass_given_kg_per_m", c.mass_given_kg_per_m},
      {"mass_given_includes_track", c.mass_given_includes_track || !c.track},
      {"structure_mass_kg_per_m", c.bridge.mass_kg_per_m},
      {"bridge_type", c.bridge_type ? eurocode::to_string(*c.bridge_type) : "not given"},
      {"mass_note",
       !c.track ? "bare deck: no track model; mass_kg_per_m holds ballast and track"
                : std::string(c.mass_given_includes_track
                                  ? "mass_kg_per_m was given with ballast and track: the track model's mass was taken off it "
                                    "(structure_mass_kg_per_m); "
                                  : "mass_kg_per_m was given as the structure alone; ") +
                      "n0, n3 and the modal groups use the structure's mass plus the track's (rails, sleepers, ballast on "
                      "the deck); the FE and interaction groups carry the same track mass as their track model's DOFs: "
                      "counted once"}};
  // A deck with torsion (issue 40): its third torsional frequency beside n3, both in the cut-off (n3 the higher).
  if (c.bridge.has_torsion() && !c.variant_n3_torsion_hz.empty()) {
    j["bridge"]["n3_torsion_hz"] = c.variant_n3_torsion_hz[0];
    j["bridge"]["cutoff_note"] =
        "max(30 Hz, 1.5 n0, n3) with n3 the higher of the third bending (n3_hz) and the third torsional (n3_torsion_hz) "
        "frequency: three modes of each of w and e·phi under a track kept (docs/eurocode.md)";
  }
  j["limits"] = eurocode::to_json(c.checks.limits);  // every limit used, with its source (issue 17)
  j["screening"] = screening_json(p);
  if (has_bounds(c)) {
    j["bounds"] = json::array();
    for (std::size_t v = 0; v < c.variants.size(); ++v) {
      const BridgeVariant& bv = c.variants[v];
      j["bounds"].push_back({{"name", bv.name},
                             {"mass_factor", bv.mass_factor},
                             {"ballast_mass_factor", bv.ballast_mass_factor},
                             {"EI_factor", bv.EI_factor},
                             {"source", bv.source},
                             {"n0_hz", c.variant_n0_hz[v]},
                             {"n3_hz", c.variant_n3_hz[v]},
                             {"acceleration_cutoff_hz", p.cutoff_of(static_cast<int>(v))}});
    }
  }
}

// The time step of a group's cases: {"dt_s", "dt_rule"} ("given" where the campaign gives dt_s), and for
// an interaction group with an automatic step, which is per speed, "dt_s_per_speed" (at speeds_kmh) with
// dt_s and dt_rule those of its highest speed.
json group_step_json(const Prepared& p, std::size_t gi) {
  const Campaign& c = *p.campaign;
  const TrainGroup& g = c.groups[gi];
  if (g.solver == GroupSolver::modal) {
    const double f_top = p.modal[gi] ? p.modal[gi]->frequencies_hz.back() : 0.0;
    return {{"dt_s", f_top > 0 ? 1.0 / (g.modal.steps_per_period * f_top) : 0.0},
            {"dt_rule", "modal: " + format_number(g.modal.steps_per_period) + " steps per period of the highest kept mode (" +
                            format_number(f_top, 4) + " Hz)"}};
  }
  const auto rule = [](const SolverSettings& s) { return s.dt_auto ? s.dt_rule : std::string("given"); };
  if (g.speeds_m_per_s.empty()) return {{"dt_s", c.solver.dt_s}, {"dt_rule", rule(c.solver)}};
  json per_speed = json::array();
  for (double v : g.speeds_m_per_s) per_speed.push_back(case_solver(c, g, v).dt_s);
  const SolverSettings last = case_solver(c, g, *std::max_element(g.speeds_m_per_s.begin(), g.speeds_m_per_s.end()));
  json j = {{"dt_s", last.dt_s}, {"dt_rule", rule(last)}};
  if (g.solver == GroupSolver::interaction && last.dt_auto) j["dt_s_per_speed"] = per_speed;
  return j;
}

// Per group: its solver, trains, speeds, band sets and frequencies (the runs' groups are in uncertainty).
json groups_json(const Prepared& p) {
  const Campaign& c = *p.campaign;
  json groups = json::array();
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi) {
    const TrainGroup& g = c.groups[gi];
    if (g.run >= 0) continue;  // an uncertain run's groups: summary.json uncertainty
    json gj = {{"name", g.name}, {"solver", to_string(g.solver)}};
    if (has_bounds(c)) gj["variant"] = c.variants[static_cast<std::size_t>(g.variant)].name;
    gj["trains"] = json::array();
    for (const auto& t : g.trains) gj["trains"].push_back(t.name);
    gj["speeds_kmh"] = json::array();
    for (double v : g.speeds_m_per_s) gj["speeds_kmh"].push_back(eurocode::speed_kmh(v));
    gj["band_sets"] = json::array();
    for (int b : group_band_sets(c, g)) gj["band_sets"].push_back(b < 0 ? "smooth" : c.irregularities.band_sets[b].name);
    if (p.modal[gi]) {
      gj["modal_frequencies_hz"] = p.modal[gi]->frequencies_hz;
      gj["n0_hz"] = p.modal[gi]->n0_hz;
      gj["mass_kg_per_m"] = modal_bridge(variant_bridge(c, g.variant), variant_track(c, g.variant)).mass_kg_per_m;
    } else {
      gj["n0_hz"] = c.variant_n0_hz[static_cast<std::size_t>(g.variant)];  // deck + track mass, as the track model carries it
    }
    gj["time_step"] = group_step_json(p, gi);  // the step each case ran with, and why (issue 38)
    if (g.solver == GroupSolver::interaction) {
      gj["vehicle_roles"] = json::array();
      for (const auto& mb : p.multibody[gi]) {
        json roles = json::array();
        if (mb)
          for (const auto& vd : mb->vehicles()) roles.push_back(to_string(vd.role));
        gj["vehicle_roles"].push_back(roles);
      }
    }
    groups.push_back(gj);
  }

  return groups;
}

// The last case of the cell that starts at `first`: consecutive cases that differ only in the
// realisation (the innermost index).
std::size_t cell_end(const std::vector<Case>& cases, std::size_t first) {
  std::size_t last = first;
  const Case& c0 = cases[first];
  while (last + 1 < cases.size() && cases[last + 1].group == c0.group && cases[last + 1].train == c0.train &&
         cases[last + 1].band == c0.band && cases[last + 1].speed == c0.speed)
    ++last;
  return last;
}

// One metric over a cell's finished cases: the values and their case indices.
struct CellColumn {
  std::vector<double> v;
  std::vector<int> idx;
};
CellColumn cell_column(const std::vector<const CaseResult*>& by_index, std::size_t first, std::size_t last,
                       const std::string& col) {
  CellColumn out;
  for (std::size_t k = first; k <= last; ++k) {
    const CaseResult* res = by_index[k];
    if (!res || res->status != "ok") continue;
    for (const auto& [name, value] : res->metrics)
      if (name == col) {
        out.v.push_back(value);
        out.idx.push_back(static_cast<int>(k));
      }
  }
  return out;
}

// The realisations of a cell that lost contact.
int cell_contact_losses(const std::vector<const CaseResult*>& by_index, std::size_t first, std::size_t last) {
  int n = 0;
  for (std::size_t k = first; k <= last; ++k) {
    const CaseResult* res = by_index[k];
    if (!res || res->status != "ok") continue;
    for (const auto& [name, value] : res->metrics)
      if (name == metric_name::contact_loss && value > 0) ++n;
  }
  return n;
}

// An uncertain run's cell: the column's statistic into the run's response (deck acceleration or
// passenger comfort, the largest over its cells), its contact loss listed (a run's cases are cases).
void add_run_response(CellReduction& r, const Prepared& p, const std::vector<Case>& cases, const Case& c0, const std::string& col,
                      const CellColumn& cc, const Stats& s) {
  const std::size_t run = static_cast<std::size_t>(p.campaign->groups[c0.group].run);
  const bool deck = parse_metric_name(col).metric == metric_name::deck_acceleration;
  if (deck || passenger_column(p, c0, col)) {
    double& y = r.run_response[deck ? 0 : 1][run];
    y = std::isnan(y) ? s.statistic : std::max(y, s.statistic);
  }
  if (col == metric_name::contact_loss)
    for (std::size_t q = 0; q < cc.v.size(); ++q)
      if (cc.v[q] > 0) {
        r.contact_loss.push_back(cases[static_cast<std::size_t>(cc.idx[q])].key);
        r.run_contact_loss[run] = true;
      }
}

// A cell's statistics of one metric as summary.json writes them.
json metric_stats_json(const Stats& s, const CheckSpec& checks, const std::vector<Case>& cases) {
  json mj = {{"mean", s.mean},
             {"std", s.std},
             {"min", s.min},
             {"max", s.max},
             {"statistic", s.statistic},
             {"max_case", cases[static_cast<std::size_t>(s.argmax)].key}};
  for (std::size_t q = 0; q < checks.percentiles.size(); ++q) {
    std::string name = label(checks.percentiles[q]);
    name.insert(name.begin(), 'p');  // (not "p" + …: GCC 12 warns -Wrestrict falsely on that, PR 105329)
    mj[name] = s.percentiles[q];
  }
  return mj;
}

// A nominal cell's metric against the governing cells: the deck acceleration per train and overall,
// passenger comfort; its contact losses listed.
void consider_governing(CellReduction& r, const Prepared& p, const std::vector<Case>& cases, const Case& c0,
                        const std::string& col, const CellColumn& cc, const Stats& s, int cell_contact_loss) {
  auto consider = [&](Governing& gv) {
    if (s.statistic > gv.value) {
      gv.value = s.statistic;
      gv.group = c0.group;
      gv.train = c0.train;
      gv.band = c0.band;
      gv.speed = c0.speed;
      gv.case_index = s.argmax;
      gv.contact_loss_cases = cell_contact_loss;
      gv.metric = col;
    }
  };
  if (parse_metric_name(col).metric == metric_name::deck_acceleration) {
    consider(r.gov_train[c0.group][c0.train]);
    consider(r.gov_all);
    if (!r.gov_deck.empty())  // a viaduct (issue 39): each deck's own, its sections found by x along the line
      if (const auto x = parse_metric_name(col).x_m) {
        const int d = deck_of(p.campaign->bridge, *x);
        if (d >= 0 && d < static_cast<int>(r.gov_deck.size())) consider(r.gov_deck[static_cast<std::size_t>(d)]);
      }
  }
  if (col == metric_name::deck_twist) consider(r.twist);  // issue 40
  // Passenger comfort: b_v in the passenger vehicles only (EN 1990 A2.4.4.3; fact sheet [Vs]).
  if (metric_vehicle(col) >= 0) {
    r.comfort_columns = true;
    if (passenger_column(p, c0, col)) consider(r.comfort);
  }
  if (col == metric_name::contact_loss)
    for (std::size_t q = 0; q < cc.v.size(); ++q)
      if (cc.v[q] > 0) r.contact_loss.push_back(cases[static_cast<std::size_t>(cc.idx[q])].key);
}

// Each metric's statistic over a cell's realisations, the envelopes over speed, the governing cells;
// an uncertain run's cells give its responses only.
CellReduction reduce_cells(const Prepared& p, const std::vector<Case>& cases, const std::vector<const CaseResult*>& by_index) {
  const Campaign& c = *p.campaign;
  CellReduction r;
  r.gov_train.resize(c.groups.size());
  if (c.bridge.n_decks() > 1) r.gov_deck.resize(static_cast<std::size_t>(c.bridge.n_decks()));
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi) r.gov_train[gi].resize(c.groups[gi].trains.size());
  const std::size_t n_runs = c.uncertain.runs.size();
  r.run_response.assign(2, std::vector<double>(n_runs, std::numeric_limits<double>::quiet_NaN()));
  r.run_complete.assign(n_runs, true);
  r.run_contact_loss.assign(n_runs, false);
  for (std::size_t first = 0; first < cases.size();) {
    const std::size_t last = cell_end(cases, first);
    const Case& c0 = cases[first];
    const TrainGroup& g = c.groups[c0.group];
    const bool sampled = g.run >= 0;  // an uncertain run's cell: its response only (uncertainty)
    const auto ekey = std::make_tuple(c0.group, c0.train, c0.band);
    if (!sampled && !r.envelopes.count(ekey)) {
      r.envelopes[ekey] = json::object();
      r.envelope_order.push_back(ekey);
    }
    json metrics = json::object();
    int n = 0;  // (the count of the cell's last column)
    const int cell_contact_loss = cell_contact_losses(by_index, first, last);
    for (const auto& col : p.case_columns[c0.group][c0.train]) {
      const CellColumn cc = cell_column(by_index, first, last, col);
      n = static_cast<int>(cc.v.size());
      if (cc.v.empty()) continue;
      const Stats s = stats_of(cc.v, cc.idx, c.checks);
      if (sampled) {
        add_run_response(r, p, cases, c0, col, cc, s);
        continue;
      }
      metrics[col] = metric_stats_json(s, c.checks, cases);
      json& env = r.envelopes[ekey];
      if (!env.contains(col) || s.statistic > env[col]["statistic"].get<double>())  // ties keep the lower speed
        env[col] = {{"statistic", s.statistic}, {"speed_kmh", eurocode::speed_kmh(c0.speed_m_per_s)}};
      consider_governing(r, p, cases, c0, col, cc, s, cell_contact_loss);
    }
    if (sampled) {
      // A run with a missing or failed case has no response (its estimate would be biased low).
      for (std::size_t k = first; k <= last; ++k)
        if (!by_index[k] || by_index[k]->status != "ok") r.run_complete[static_cast<std::size_t>(g.run)] = false;
    } else {
      r.cells.push_back({{"group", g.name},
                         {"train", g.trains[c0.train].name},
                         {"band", c0.band < 0 ? "smooth" : c.irregularities.band_sets[c0.band].name},
                         {"speed_kmh", eurocode::speed_kmh(c0.speed_m_per_s)},
                         {"n_expected", last - first + 1},
                         {"n", n},
                         {"metrics", metrics}});
    }
    first = last + 1;
  }
  return r;
}

// Per (group, train, band set) and metric: the largest statistic over speed, and its speed.
json envelopes_json(const Campaign& c, const CellReduction& r) {
  json envelopes = json::array();
  for (const auto& k : r.envelope_order) {
    const auto [gi, ti, b] = k;
    envelopes.push_back({{"group", c.groups[gi].name},
                         {"train", c.groups[gi].trains[ti].name},
                         {"band", b < 0 ? "smooth" : c.irregularities.band_sets[b].name},
                         {"metrics", r.envelopes.at(k)}});
  }
  return envelopes;
}

// The deck acceleration's governing cell and case, overall and per train.
json governing_json(const Campaign& c, const std::vector<Case>& cases, const CellReduction& r) {
  auto gov_json = [&](const Governing& gv) -> json {
    if (!gv.found()) return nullptr;
    const TrainGroup& g = c.groups[gv.group];
    return {{"group", g.name},
            {"train", g.trains[gv.train].name},
            {"band", gv.band < 0 ? "smooth" : c.irregularities.band_sets[gv.band].name},
            {"speed_kmh", eurocode::speed_kmh(g.speeds_m_per_s[gv.speed])},
            {"metric", gv.metric},
            {"statistic", gv.value},
            {"case", cases[static_cast<std::size_t>(gv.case_index)].key}};
  };
  json governing = {{"quantity", "deck acceleration (a_filtered_ms2), checked statistic"}, {"overall", gov_json(r.gov_all)}};
  governing["per_train"] = json::array();
  for (const auto& row : r.gov_train)
    for (const auto& gv : row)
      if (gv.found()) governing["per_train"].push_back(gov_json(gv));
  return governing;
}

}  // namespace

CellReduction aggregate_cells(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                              const std::vector<const CaseResult*>& by_index, bool complete, int n_failed, json& j) {
  const Campaign& c = *p.campaign;
  summary_head(p, cases, results, complete, n_failed, j);
  j["groups"] = groups_json(p);
  CellReduction r = reduce_cells(p, cases, by_index);
  j["cells"] = std::move(r.cells);
  j["envelopes"] = envelopes_json(c, r);
  j["governing"] = governing_json(c, cases, r);
  if (c.uncertain.enabled())
    j["uncertainty"] = uncertainty_of_runs(c, r.run_response, r.run_complete, r.run_contact_loss, r.comfort_columns);
  j["contact_loss_cases"] = r.contact_loss;
  return r;
}

}  // namespace viaduct::campaigns
