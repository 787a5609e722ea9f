#pragma once
// Numerical guards of a campaign, for summary.json and the report: the passage warnings of
// engine/simulate.hpp (coarse dt or mesh against the EN 1990 cut-off, a short approach, tensile contact)
// per train group, the cases that failed or diverged (a status, never a number), and the convergence
// check on request ("convergence": true): the governing case rerun with dt/2 and a mesh twice as fine.

#include <nlohmann/json.hpp>
#include <string>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "campaigns/file/expansion.hpp"
#include "campaigns/cases/cases.hpp"

namespace viaduct::campaigns {

// The spans (0-based) with no deck section in their middle half, where their first modes peak: the deck
// acceleration is then not checked on that span (campaign_warnings warns; the verdict cannot pass).
std::vector<int> spans_without_middle_section(const Campaign& campaign);

// The modes up to the acceleration cut-off (the deck with the track's mass, nominal bridge) that move the
// deck most over an elastic support and that the sections see at less than half of that: a deck pitching
// or bouncing on its bearings has its largest acceleration there, and a mid-span section sits at its node
// (20 m on 3.5·10⁹ N/m bearings: 3.01 m/s² at mid-span passed, 4.34 at x = 17.5 m and 6.27 at the end).
// Simple spans on rigid supports never qualify (their modes are 0 over the supports).
struct UnseenBearingMode {
  int mode = 0;                                      // 1-based
  double frequency_hz = 0.0, x_m = 0.0, seen = 0.0;  // where it peaks; the sections' largest |φ| over that
};
std::vector<UnseenBearingMode> unseen_bearing_modes(const Prepared& prepared);

// The modes up to the acceleration cut-off that the FE model's Rayleigh damping (fitted at its
// rayleigh_modes) damps more than rayleigh_overdamping_factor × the bridge's ζ, per bridge variant an FE
// or interaction group runs on: their response is under-read (a simple span fitted at modes 2 and 3 gives
// mode 1 37/13 ζ). A simple span's third mode gets 1.9 × through modes 1 and 2: allowed here, and measured
// by damping_bracket_check.
// A deck with torsion (issue 40): its torsional modes up to the cut-off too (mode: of the FE model), on a
// viaduct each deck's, alone under the same track with its own fit (deck: 0-based).
struct OverdampedMode {
  int variant = 0;
  int mode = 0;  // 1-based, of the deck with the track's mass
  double frequency_hz = 0.0, damping_ratio = 0.0, target_ratio = 0.0;
  bool torsional = false;
  int deck = -1;  // a viaduct's torsional mode: the deck alone it was found on; −1 the bridge's
};
inline constexpr double rayleigh_overdamping_factor = 2.0;
std::vector<OverdampedMode> rayleigh_overdamped_modes(const Prepared& prepared);

// The Rayleigh damping of the FE models is fitted at two modes (bridge.rayleigh_modes, default 1 and 2);
// the kept modes above the second are damped more than the bridge's ζ (a simple span's third 1.9 ×), which
// under-reads them (elastic bearings, HSLM-A2: 2.63 m/s² with the default fit, 3.83 fitted at modes 1 and
// 3, 4.02 with ζ on every mode). The FE groups' largest deck acceleration case is rerun with the damping
// fitted at the first mode and the highest bridge mode up to the acceleration cut-off, which damps no
// kept mode more than ζ. Returns {"rayleigh_modes", "bracketing_rayleigh_modes", "case", "status",
// "value", "refined_value", "relative_change", "resolved"} (resolved: within convergence_tolerance of
// `verdict_value` and not above `limit`), null when no FE case ran or the fit already brackets them.
// In two parts (issue 41: the rerun beside the other post-run reruns, the judgement after the checks before
// it): damping_bracket_rerun gives every key but "resolved"; damping_bracket_check adds it (and reruns
// itself without `rerun`).
nlohmann::json damping_bracket_rerun(const Prepared& prepared, const std::vector<Case>& cases,
                                     const std::vector<CaseResult>& results);
nlohmann::json damping_bracket_check(const Prepared& prepared, const std::vector<Case>& cases,
                                     const std::vector<CaseResult>& results, double verdict_value, double limit,
                                     const nlohmann::json* rerun = nullptr);

// The deck acceleration is read at the campaign's sections only (outputs.sections_m): a section at 5.5 m of
// a 20 m span passed at 3.34 m/s² where mid-span reads 4.02, and sections at 10 and 17.5 m of a deck on
// elastic bearings passed at 3.31 where x = 19.5 m reads 4.41 (sixth review). Each group's case with the
// largest deck acceleration is rerun with sections at every deck node off the rigid supports (at most
// max_coverage_sections, evenly): {"sections", "tolerance", "cases": [{"group", "case", "value", "status",
// "refined_value", "x_m", "relative_change", "decisive", "resolved"}], "resolved"} (resolved: within
// section_tolerance of its value, or of `verdict_value` where that is higher, and not above `limit`),
// null when no case has a deck acceleration.
inline constexpr std::size_t max_coverage_sections = 120;
// As the damping bracket, in two parts: section_coverage_rerun without the "resolved" keys.
nlohmann::json section_coverage_rerun(const Prepared& prepared, const std::vector<Case>& cases,
                                      const std::vector<CaseResult>& results);
nlohmann::json section_coverage_check(const Prepared& prepared, const std::vector<Case>& cases,
                                      const std::vector<CaseResult>& results, double verdict_value, double limit,
                                      const nlohmann::json* rerun = nullptr);

// [{"scope": "<group>/<train>", "message"}] — the same message once, with the first scope that raised
// it; the approach is checked at the group's highest speed (the longest transient in metres). Tensile
// contact comes from the cases' contact_loss metric (one warning counting the cases).
nlohmann::json campaign_warnings(const Prepared& prepared, const std::vector<Case>& cases,
                                 const std::vector<CaseResult>& results);

// [{"key", "status", "message"}] of every case whose status is not "ok", in case order.
nlohmann::json failed_cases(const std::vector<CaseResult>& results);

// The relative change a discretisation rerun may make and still be called converged (issue 38: it was 5 %,
// and a 3.0 % change under dt/2 was "converged"): the dt/2 + halved-element rerun (convergence_check), the
// damping bracket (damping_bracket_check). Within it the verdict still takes the larger value
// (campaigns/procedure/post_run.cpp): "converged" means ≤ 1 %.
inline constexpr double convergence_tolerance = 0.01;
// The rerun over every deck node (section_coverage_check) keeps its own 5 %: it is not a discretisation
// error but where the sections sit, and the verdict takes the all-node value of the largest case whatever
// the tolerance; the tolerance only judges whether the sections can be trusted for the cases not rerun. A
// simple span's peak lies a few % off mid-span whenever mode 3 or the bogies skew it (25 m at 8 Hz,
// HSLM-A9 at 249.6 km/h: 2.419 m/s² at x = 11 m against 2.305 at mid-span, 4.9 %), so 1 % would leave every
// campaign with the default mid-span section unresolved although its value is already the deck's peak.
// Residual risk: a case not rerun whose off-section peak rises more than the largest case's (docs/campaign.md).
inline constexpr double section_tolerance = 0.05;
// The speed refinement's own (speed_refinement_check): how far a peak found between the speeds analysed may
// rise above the curve's analysed maximum before the speeds are said not to resolve it. Not a
// discretisation error: the search itself finds the peak (down to speed_refinement_step_kmh) and its value
// becomes the verdict's; the tolerance judges only whether the grid was fine enough to trust that the
// search saw every peak. A lightly damped resonance rises by several % between speeds 2–5 km/h apart (ICE 2
// on the seed deck, ζ 0.5 %: 1.11 m/s² at the peak, 1.02 on a 2 km/h grid) — 1 % would call nearly every
// curve at the EN's own increments unresolved although the value is already the searched peak's.
inline constexpr double speed_refinement_tolerance = 0.05;

// On by default ("convergence": false turns it off, issue 19): reruns the governing case of every
// verdict whose value is a case's metric — the deck acceleration (summary["governing"]["overall"]) and the
// passenger comfort (its governing cell's largest realisation) — with every time step halved (solver,
// interaction_solver, modal steps_per_period doubled) and bridge and rail elements halved, the filter
// cut-off of the deck acceleration kept (it defines the checked quantity); returns
// {"dt_s", "refined_dt_s", "element_m", …, "tolerance", "converged" (every check within it),
//  "checks": [{"check", "case", "metric", "status", "value", "refined_value", "relative_change", "converged"}],
//  and the first check's keys at the top level}. null when no verdict has a governing case.
// The verdicts' governing cases (the deck acceleration's and the passenger comfort's) rerun with their
// time histories, whatever outputs.keep_histories says (issue 19): key → result, history_csv filled. The
// report plots them; convergence_check compares its refined runs with them.
// Cases of one train and speed (the deck acceleration's and the comfort's often are) share a time loop
// (run_cases_in_blocks), each bit-identical to it alone.
std::map<std::string, CaseResult> rerun_governing_cases(const Prepared& prepared, const std::vector<Case>& cases,
                                                        const nlohmann::json& summary);

// The governing cases under dt/2 and halved elements (issue 41: run beside the other post-run reruns):
// the refined campaign, its models and the cases' results by key; done false when there are no targets.
struct ConvergenceReruns {
  std::unique_ptr<Campaign> fine;
  std::unique_ptr<Prepared> refined;
  std::map<std::string, CaseResult> results;
  bool done = false;
};
ConvergenceReruns convergence_reruns(const Prepared& prepared, const std::vector<Case>& cases, const nlohmann::json& summary);
// reruns: convergence_reruns of the same summary (null: run here).
nlohmann::json convergence_check(const Prepared& prepared, const std::vector<Case>& cases, const nlohmann::json& summary,
                                 const std::map<std::string, CaseResult>& governing, const ConvergenceReruns* reruns = nullptr);

// A resonance peak is narrow on a lightly damped deck (ICE 2 on the seed's bridge, ζ = 0.5 %: 1.11 m/s² at
// 218.7 km/h, 1.02 from a 2 km/h grid, 0.94 from 5 km/h, 0.85 from 25 km/h), so EN 1991-2 6.4.6.2 asks for
// smaller speed increments near the resonant speeds. Checked from the results (on with "convergence"),
// for each (check id, limit) of `checks` — "deck_acceleration" (the largest over the sections) and
// "passenger_comfort" (the largest over the passenger car bodies): on each train's curve against speed —
// one per (group, train): its smooth-rail cases, or its first band's first realisation when the group runs
// no smooth rail; nominal bridge and bounds — every local maximum of at least speed_refinement_fraction ×
// the limit is searched for the peak between its neighbouring speeds (the same case but for the speed;
// both sides of the best speed at half the larger gap, halved down to speed_refinement_step_kmh). A peak
// above the analysed maximum by more than speed_refinement_tolerance, or above the limit, means the speeds do
// not resolve it — unless the peak stays within the tolerance of the verdict's own value, which it then
// cannot change (a small local maximum refined upwards below the governing one). Returns {"tolerance", "fraction_of_limit", "step_kmh", "reruns", "resolved", "points":
// [{"check", "limit", "verdict_value", "group", "train", "band", "speed_kmh", "value", "refined_speed_kmh", "refined_value",
// "relative_change", "status", "resolved"}]} (one point per local maximum), null when no curve has such a
// maximum and two speeds. The searches run on n_threads (the points and values do not depend on it).
inline constexpr double speed_refinement_fraction = 0.5;
inline constexpr double speed_refinement_step_kmh = 0.5;
// Besides the local maxima, each predicted resonance — v = n0·D/i of an HSLM train (i ≤ 4), v = n0·λ at
// the peaks λ of a real train's load spectrum (eurocode::train_resonance_wavelengths) — that no speed
// analysed lies within speed_refinement_step_kmh of — from 40 m/s (EN 1991-2 6.4.6.2 [M]) to the highest
// speed analysed — is run at its speed and, if that reaches the fraction of the limit, searched within
// ± speed_refinement_window_kmh (n0 is the bridge's with the track's mass: the peak lies near, not at it);
// its point ("resonance": {frequency_hz, wavelength_m, order}) compares the peak with the curve's largest
// analysed value.
inline constexpr double speed_refinement_window_kmh = 5.0;
// Above this step between the speeds of a group with real trains, campaign_warnings says so (practice,
// fact sheet §2.3: "≤ 5 km/h"; EN 1991-2 fixes no step).
inline constexpr double max_real_train_speed_step_kmh = 5.0;
struct RefinedCheck {
  std::string id;  // "deck_acceleration" or "passenger_comfort"
  double limit = 0.0;
  double value = 0.0;  // the verdict's value: a peak found below it (within the tolerance) changes nothing
};
nlohmann::json speed_refinement_check(const Prepared& prepared, const std::vector<Case>& cases,
                                      const std::vector<CaseResult>& results, const std::vector<RefinedCheck>& checks,
                                      int n_threads = 1);
// speed_refinement_check in parts (issue 41: its searches beside the other post-run reruns): the searches
// for `checks` planned from the results; search(t) runs one (on any thread, each search its own); result()
// is speed_refinement_check's for final_checks — a subset of the planned checks in their order (the
// verdicts still passing), with their values as they stand then.
class SpeedRefinement {
 public:
  SpeedRefinement(const Prepared& prepared, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                  const std::vector<RefinedCheck>& checks);
  ~SpeedRefinement();
  SpeedRefinement(const SpeedRefinement&) = delete;
  SpeedRefinement& operator=(const SpeedRefinement&) = delete;
  int n_searches() const;
  void search(int t);
  nlohmann::json result(const std::vector<RefinedCheck>& final_checks) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The checked quantity of a case: the largest deck acceleration over the sections, or the largest
// car-body acceleration over the passenger vehicles (EN 1990 A2.4.4.3); nullopt without one.
std::optional<double> checked_peak(const Prepared& p, const Case& k, const CaseResult& r, const std::string& check);

// A case's largest deck acceleration and its section, over the sections on deck d of a viaduct (d < 0: every
// section, checked_peak's "deck_acceleration"); nullopt without one (issue 39: a deck's own post-run reruns).
struct DeckAccelerationPeak {
  double value = 0.0;
  std::optional<double> x_m;
};
std::optional<DeckAccelerationPeak> deck_acceleration_peak(const Campaign& c, const CaseResult& r, int d = -1);

}  // namespace viaduct::campaigns
