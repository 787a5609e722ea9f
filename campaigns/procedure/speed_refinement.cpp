#include "campaigns/procedure/guards.hpp"
#include "campaigns/cases/case_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "input/json_input.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"
#include "engine/beam.hpp"
#include "engine/simulate.hpp"

// The speed refinement (guards.hpp speed_refinement_check): peaks between the speeds analysed and the
// resonances none of them is near (EN 1991-2 6.4.6.2).
namespace viaduct::campaigns {

using json = nlohmann::json;

namespace {

// The cases of each train's curve against speed (speed index → case index), per (group, train): the
// smooth rail's, or the first band's first realisation where the group has no smooth rail.
std::map<std::pair<int, int>, std::map<int, std::size_t>> speed_curves(const Campaign& c, const std::vector<Case>& cases) {
  std::map<std::pair<int, int>, int> band_of;  // the band each curve follows
  std::map<std::pair<int, int>, std::map<int, std::size_t>> curves;
  auto smooth = [&](int b) { return b < 0 || c.irregularities.band_sets[static_cast<std::size_t>(b)].smooth; };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& k = cases[i];
    const TrainGroup& g = c.groups[static_cast<std::size_t>(k.group)];
    if (g.run >= 0 || k.realisation != 0) continue;  // an uncertain run is one sample, not a design curve
    const auto key = std::make_pair(k.group, k.train);
    auto [it, fresh] = band_of.try_emplace(key, k.band);
    if (!fresh && it->second != k.band && smooth(k.band) && !smooth(it->second)) {  // the smooth rail wins
      it->second = k.band;
      curves[key].clear();
    }
    if (it->second == k.band) curves[key].emplace(k.speed, i);
  }
  return curves;
}

}  // namespace

// The peak between a local maximum's neighbouring speeds lo ≤ at ≤ hi: both sides of the best speed at
// half the larger gap, halving until the step is below speed_refinement_step_kmh. Outside the anonymous
// namespace: SpeedRefinement::Impl holds them (in a unity build GCC would warn, -Wsubobject-linkage).
struct PeakSearch {
  double speed_m_per_s, value;
  std::string status = "ok", message;
  int reruns = 0;
  double x_m = std::numeric_limits<double>::quiet_NaN();  // a rerun's deck acceleration peak: its section
};

namespace {

// A predicted resonance (value NaN: not analysed) is run at its speed first, and searched only if that
// reaches `floor` (the local maxima's threshold).
PeakSearch search_peak(const Prepared& p, const Case& at, double value, double lo, double hi, const std::string& check,
                       double floor = 0.0) {
  PeakSearch s{at.speed_m_per_s, value, "ok", "", 0};
  double last_x = std::numeric_limits<double>::quiet_NaN();
  // The case at speed x: its value, or nullopt with the status and message kept.
  auto run_at = [&](double x) -> std::optional<double> {
    Case k = at;
    k.speed_m_per_s = x;
    if (x != at.speed_m_per_s) k.key = at.key + "~" + speed_label_kmh(x);
    const CaseResult r = run_case(p, k);
    ++s.reruns;
    const auto peak = checked_peak(p, k, r, check);
    if (!peak) {
      s.status = r.status == "ok" ? "no_value" : r.status;
      s.message = r.message;
      s.speed_m_per_s = x;
    }
    // The peak's section (on a viaduct it names the deck a refined peak stands on, issue 39).
    const auto at = check == "deck_acceleration" ? deck_acceleration_peak(*p.campaign, r) : std::nullopt;
    last_x = at && at->x_m ? *at->x_m : std::numeric_limits<double>::quiet_NaN();
    return peak;
  };
  if (std::isnan(value)) {
    const auto peak = run_at(at.speed_m_per_s);
    if (!peak) return s;
    s.value = *peak;
    s.x_m = last_x;
    if (s.value < floor) return s;
  }
  for (double step = 0.5 * std::max(at.speed_m_per_s - lo, hi - at.speed_m_per_s); step * 3.6 > 0.5 * speed_refinement_step_kmh;
       step *= 0.5) {
    const double centre = s.speed_m_per_s;
    for (const double x : {centre - step, centre + step}) {
      if (x < lo || x > hi || s.status != "ok") continue;
      if (const auto peak = run_at(x); peak && *peak > s.value) {
        s.value = *peak;
        s.speed_m_per_s = x;
        s.x_m = last_x;
      }
    }
  }
  return s;
}

// The predicted resonances of a curve's train on its bridge variant (n0 with the track's mass) from
// 40 m/s (EN 1991-2 6.4.6.2 [M], or the lowest speed analysed if lower) to the highest speed analysed,
// with no speed analysed within speed_refinement_step_kmh of them: what a local maximum of the analysed
// curve cannot show (speeds 144, 200, 240 km/h read 1.98 m/s² where HSLM-A7's resonance at 174 km/h gives
// 3.55). An HSLM train's are v = n0·D/i (i ≤ 4, D of Table 6.3: EN 1991-2 6.4.6.3 practice, as the
// Eurocode speeds refine); a real train, with coaches of several lengths, has no single D: its are
// v = n0·λ at the peaks λ of its load spectrum (eurocode::train_resonance_wavelengths, order 1).
std::vector<eurocode::ResonantSpeed> unanalysed_resonances(const Prepared& p, const std::vector<Case>& cases,
                                                           const std::vector<std::size_t>& idx) {
  const Campaign& c = *p.campaign;
  const Case& k = cases[idx.front()];
  const TrainGroup& g = c.groups[static_cast<std::size_t>(k.group)];
  const TrainEntry& train = g.trains[static_cast<std::size_t>(k.train)];
  const double lo = std::min(40.0, cases[idx.front()].speed_m_per_s), hi = cases[idx.back()].speed_m_per_s;
  // A viaduct (issue 39): every deck's own n0 predicts resonances (a deck stiffer than the lowest resonates
  // at speeds the lowest n0 does not name).
  std::vector<double> n0s{c.variant_n0_hz.at(static_cast<std::size_t>(g.variant))};
  if (static_cast<std::size_t>(g.variant) < c.variant_deck_n0_hz.size() &&
      !c.variant_deck_n0_hz[static_cast<std::size_t>(g.variant)].empty())
    n0s = c.variant_deck_n0_hz[static_cast<std::size_t>(g.variant)];  // a bound's own decks too
  std::vector<eurocode::ResonantSpeed> candidates;
  for (const double n0 : n0s) {
    const auto& table = eurocode::hslm_a_table();
    const auto row =
        std::find_if(table.begin(), table.end(), [&](const eurocode::HslmAParameters& h) { return h.name == train.name; });
    if (row != table.end() && train.spec == json(train.name)) {
      for (int i = 1; i <= 4; ++i) candidates.push_back({n0 * row->coach_length_m / i, n0, row->coach_length_m, i, true});
    } else {
      const TrainModel* mb = p.multibody[static_cast<std::size_t>(k.group)][static_cast<std::size_t>(k.train)].get();
      const std::vector<Axle> axles = mb ? mb->static_axle_loads() : train.axles;
      // A peak worth a run: a main peak of the spectrum (at least a quarter of a coherent train's load; the
      // side lobes of N equal coaches stay below 0.22 of theirs: ICE 2's 0.12–0.14 beside its 0.29–0.49
      // peaks), or clearly more than the analysed speeds already load the first mode with.
      double analysed = 0.0;
      for (std::size_t j : idx) analysed = std::max(analysed, eurocode::train_load_spectrum(axles, cases[j].speed_m_per_s / n0));
      for (const auto& w : eurocode::train_resonance_wavelengths(axles, lo / n0, hi / n0))
        if (w.amplitude >= 0.25 || w.amplitude > 1.5 * analysed)
          candidates.push_back({n0 * w.wavelength_m, n0, w.wavelength_m, 1, true});
    }
  }
  std::vector<eurocode::ResonantSpeed> out;
  for (const auto& r : candidates) {
    if (r.speed_m_per_s < lo || r.speed_m_per_s > hi) continue;
    const bool analysed = std::any_of(idx.begin(), idx.end(), [&](std::size_t j) {
      return std::abs(cases[j].speed_m_per_s - r.speed_m_per_s) * 3.6 <= speed_refinement_step_kmh;
    });
    if (!analysed) out.push_back(r);
  }
  return out;
}

}  // namespace

// The local maxima and resonances to search, in (check, curve, speed) order: the points' order whatever
// the threads.
struct SpeedRefinement::Impl {
  struct Task {
    std::string check;
    double limit, verdict_value, value, lo, hi;
    std::size_t at;
    std::optional<eurocode::ResonantSpeed> resonance;  // a predicted resonance between or beside the speeds analysed
  };
  const Prepared& p;
  const std::vector<Case>& cases;
  std::vector<Task> tasks;
  std::vector<PeakSearch> found;
};

SpeedRefinement::SpeedRefinement(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                                 const std::vector<RefinedCheck>& checks)
    : impl_(new Impl{p, cases, {}, {}}) {
  const Campaign& c = *p.campaign;
  std::vector<const CaseResult*> by_index(cases.size(), nullptr);
  for (const CaseResult& r : results)
    if (r.index >= 0 && static_cast<std::size_t>(r.index) < cases.size()) by_index[static_cast<std::size_t>(r.index)] = &r;
  std::vector<Impl::Task>& tasks = impl_->tasks;
  const auto curves = speed_curves(c, cases);
  for (const auto& [check, limit, verdict_value] : checks)
    for (const auto& [gt, curve] : curves) {
      std::vector<std::size_t> idx;
      std::vector<double> v;
      for (const auto& [speed, i] : curve)
        if (const auto peak = by_index[i] ? checked_peak(p, cases[i], *by_index[i], check) : std::nullopt) {
          idx.push_back(i);  // a failed case is reported as such elsewhere
          v.push_back(*peak);
        }
      for (std::size_t k = 0; idx.size() >= 2 && k < idx.size(); ++k) {
        const bool local_max = (k == 0 || v[k] >= v[k - 1]) && (k + 1 == idx.size() || v[k] >= v[k + 1]);
        if (!local_max || v[k] < speed_refinement_fraction * limit) continue;
        const double here = cases[idx[k]].speed_m_per_s;
        tasks.push_back({check, limit, verdict_value, v[k], k > 0 ? cases[idx[k - 1]].speed_m_per_s : here,
                         k + 1 < idx.size() ? cases[idx[k + 1]].speed_m_per_s : here, idx[k], std::nullopt});
      }
      if (idx.empty()) continue;
      const double top = *std::max_element(v.begin(), v.end());
      for (const eurocode::ResonantSpeed& res : unanalysed_resonances(p, cases, idx)) {
        const double w = speed_refinement_window_kmh / 3.6;
        tasks.push_back({check, limit, verdict_value, top, res.speed_m_per_s - w, res.speed_m_per_s + w, idx.front(), res});
      }
    }
  impl_->found.resize(tasks.size());
}

SpeedRefinement::~SpeedRefinement() = default;

int SpeedRefinement::n_searches() const { return static_cast<int>(impl_->tasks.size()); }

void SpeedRefinement::search(int t) {
  const Impl::Task& k = impl_->tasks[static_cast<std::size_t>(t)];
  const std::vector<Case>& cases = impl_->cases;
  if (!k.resonance) {
    impl_->found[static_cast<std::size_t>(t)] = search_peak(impl_->p, cases[k.at], k.value, k.lo, k.hi, k.check);
    return;
  }
  Case at = cases[k.at];  // the curve's case at the resonance's speed
  at.speed_m_per_s = k.resonance->speed_m_per_s;
  at.key = cases[k.at].key + "~" + speed_label_kmh(at.speed_m_per_s);
  impl_->found[static_cast<std::size_t>(t)] =
      search_peak(impl_->p, at, NAN, k.lo, k.hi, k.check, speed_refinement_fraction * k.limit);
}

json SpeedRefinement::result(const std::vector<RefinedCheck>& final_checks) const {
  const Campaign& c = *impl_->p.campaign;
  const std::vector<Case>& cases = impl_->cases;
  json points = json::array();
  bool resolved = true;
  int reruns = 0;
  for (std::size_t t = 0; t < impl_->tasks.size(); ++t) {
    const Impl::Task& k = impl_->tasks[t];
    // Only the checks still asked for, with the verdict's value as it stands now (the earlier post-run
    // checks may have raised it); a check no longer passing was searched for nothing.
    const auto fc =
        std::find_if(final_checks.begin(), final_checks.end(), [&](const RefinedCheck& x) { return x.id == k.check; });
    if (fc == final_checks.end()) continue;
    const double verdict_value = fc->value;
    const PeakSearch& s = impl_->found[t];
    const Case& at = cases[k.at];
    reruns += s.reruns;
    const double change = k.value > 0 ? (s.value - k.value) / k.value : (s.value > 0 ? INFINITY : 0.0);
    const double baseline = std::max(k.value, verdict_value);
    const bool ok = s.status == "ok" && s.value <= baseline * (1 + speed_refinement_tolerance) && !(s.value > k.limit);
    const TrainGroup& g = c.groups[static_cast<std::size_t>(at.group)];
    json pt = {{"check", k.check},
               {"limit", k.limit},
               {"verdict_value", verdict_value},
               {"group", g.name},
               {"train", g.trains[static_cast<std::size_t>(at.train)].name},
               {"band", at.band < 0 ? std::string("smooth") : c.irregularities.band_sets[static_cast<std::size_t>(at.band)].name},
               {"speed_kmh", k.resonance ? k.resonance->speed_m_per_s * 3.6 : at.speed_m_per_s * 3.6},
               {"value", k.value},
               {"refined_speed_kmh", s.speed_m_per_s * 3.6},
               {"status", s.status},
               {"resolved", ok}};
    if (k.resonance)
      pt["resonance"] = {{"frequency_hz", k.resonance->frequency_hz},
                         {"wavelength_m", k.resonance->wavelength_m},
                         {"order", k.resonance->order}};
    if (s.status == "ok") {
      pt["refined_value"] = s.value;
      if (std::isfinite(s.x_m)) pt["refined_x_m"] = s.x_m;  // a rerun's peak section (the analysed case's: absent)
      if (std::isfinite(change)) pt["relative_change"] = change;
    } else {
      pt["message"] = s.message;
    }
    resolved = resolved && ok;
    points.push_back(pt);
  }
  if (points.empty()) return nullptr;
  return {{"tolerance", speed_refinement_tolerance},
          {"fraction_of_limit", speed_refinement_fraction},
          {"step_kmh", speed_refinement_step_kmh},
          {"reruns", reruns},
          {"resolved", resolved},
          {"points", points}};
}

json speed_refinement_check(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                            const std::vector<RefinedCheck>& checks, int n_threads) {
  SpeedRefinement r(p, cases, results, checks);
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, n_threads))
  for (int t = 0; t < r.n_searches(); ++t) r.search(t);
  return r.result(checks);
}

}  // namespace viaduct::campaigns
