// Deck twist and the torsional frequency of a deck with torsion (campaigns/procedure/deck_twist.hpp, issue 40).
#include "campaigns/procedure/deck_twist.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/procedure/dynamic_factors.hpp"
#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/sparse_ldlt.hpp"

namespace viaduct::campaigns {

namespace {

constexpr double twist_base_m = 3.0;  // EN 1990 A2.4.4.2.2(2): the twist over a length of 3 m
// EN 1990 A2.4.4.2.2(2) recommended values [Vs] (fact sheet; confirmed: NBN EN 1990 ANB:2021, French
// railway-bridge code, Infrabel PTR CE01): t1, t2, t3 by the line speed, and the total twist tT.
constexpr double t1_mm = 4.5, t2_mm = 3.0, t3_mm = 1.5, total_mm = 7.5;
constexpr const char* twist_source =
    "EN 1990 A2.4.4.2.2 (confirmed: NBN EN 1990 ANB:2021, French railway-bridge code, Infrabel PTR CE01)";
// EN 1991-2 Fig. 6.9 [Vs]: the box "n_T > 1.2 n0" (else a dynamic analysis including torsion).
constexpr double torsion_ratio = 1.2;

// The limit by the speed class, EN's or the campaign's "limits" (deck_twist_t1/t2/t3_mm_per_3m), with its source.
struct TwistLimit {
  double value_mm = 0.0;
  std::string source;
  bool overridden = false;
};
TwistLimit twist_limit(const Campaign& c, double line_kmh) {
  const eurocode::DesignLimits& l = c.checks.limits;
  const std::optional<eurocode::Limit>& given = line_kmh <= 120.0   ? l.deck_twist_t1_mm_per_3m
                                                : line_kmh <= 200.0 ? l.deck_twist_t2_mm_per_3m
                                                                    : l.deck_twist_t3_mm_per_3m;
  if (given) return {given->value, given->source, true};
  return {line_kmh <= 120.0 ? t1_mm : line_kmh <= 200.0 ? t2_mm : t3_mm, twist_source, false};
}
void set_twist_limit(eurocode::Verdict& v, const TwistLimit& lim) {
  v.limit = lim.value_mm;
  v.limit_source = lim.source;
  v.limit_overridden = lim.overridden;
  v.limit_unverified = false;
}

// The speed that classes the twist limit (km/h): the line's maximum speed; without one the fastest speed
// analysed (≥ the line speed). Its words for the note.
struct TwistSpeedClass {
  double v_m_per_s = 0.0, v_kmh = 0.0;
  std::string from;
};
TwistSpeedClass twist_speed_class(const Campaign& c) {
  const std::optional<double> line = c.checks.line_speed_m_per_s ? c.checks.line_speed_m_per_s : c.speeds_line_speed_m_per_s;
  double v = line.value_or(0.0);
  if (!line)
    for (const TrainGroup& g : c.groups)
      if (!g.speeds_m_per_s.empty()) v = std::max(v, g.speeds_m_per_s.back());
  const double v_kmh = v * 3.6;
  return {v, v_kmh,
          line ? "the line speed " + label(v_kmh) + " km/h"
               : "the fastest speed analysed, " + label(v_kmh) + " km/h (no line speed given)"};
}

bool has_fe_group(const Campaign& c) {
  for (const TrainGroup& g : c.groups)
    if (g.solver != GroupSolver::modal) return true;
  return false;
}

}  // namespace

TwistPeak deck_twist_peak(const BridgeInput& deck, double e_m, double gauge_m, const eurocode::VerticalLoadModel& load,
                          double alpha, double step_m) {
  BridgeInput b = deck;
  b.track_eccentricity_m = {e_m};
  b.loaded_track = 0;
  const StructureModel m = StructureModel::build(b, std::nullopt);
  const BeamMesh& beam = m.bridge_beam();
  const std::vector<double>& xs = beam.node_x;
  const double x0 = beam.x_begin(), x1 = beam.x_end(), tol = 1e-9 * std::max(1.0, x1);
  // The windows' starts: Δφ(a) is linear between nodes and nodes − 3 m, so its extremes are at those.
  std::vector<double> starts;
  for (double x : xs)
    for (double a : {x, x - twist_base_m})
      if (a >= x0 - tol && a + twist_base_m <= x1 + tol) starts.push_back(std::clamp(a, x0, x1 - twist_base_m));
  std::sort(starts.begin(), starts.end());
  starts.erase(std::unique(starts.begin(), starts.end(), [&](double a, double c) { return std::abs(a - c) <= tol; }),
               starts.end());
  // s·Δφ over every window from a unit downward load at every node (fork supports: K is definite).
  LdltFactor chol(m.stiffness(), FillOrdering::amd, "deck_twist_peak: K");
  std::vector<std::vector<double>> y(starts.size(), std::vector<double>(xs.size()));
  Eigen::VectorXd f(m.n_dofs()), u(m.n_dofs());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    f.setZero();
    add_axle_loads(m, {{0.0, 1.0}}, xs[i], f);
    chol.solve(f, u);
    for (std::size_t w = 0; w < starts.size(); ++w)
      y[w][i] =
          gauge_m * (twist_at(beam, starts[w] + twist_base_m, 1.0).evaluate(u) - twist_at(beam, starts[w], 1.0).evaluate(u));
  }
  TwistPeak best;
  for (std::size_t w = 0; w < starts.size(); ++w) {
    std::vector<eurocode::InfluenceKnot> line(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) line[i] = {xs[i], y[w][i]};
    const double t =
        std::max(eurocode::max_load_effect(line, load, 1.0, step_m), eurocode::max_load_effect(line, load, -1.0, step_m)) *
        (load.classified ? alpha : 1.0) * 1e3;
    if (t > best.twist_mm_per_3m) best = {t, starts[w]};
  }
  return best;
}

namespace {

// EN 1990 A2.4.4.2.2 on one deck: the worst twist over the load models, × Φ; x on the line's axis.
struct DeckTwistPeak {
  double t_mm = 0.0, x_m = 0.0, Phi = 1.0;
  std::string from;
};
DeckTwistPeak deck_twist_of(const Campaign& c, int d, double e_worst) {
  const eurocode::DesignCheckInput in = design_check_input(c);
  const bool viaduct = c.bridge.n_decks() > 1;
  const BridgeInput one = viaduct ? deck_alone(c.bridge, d) : c.bridge;
  // Φ as the design load effects take it (EN 1991-2 6.4.5.2: Eq. 6.4 Φ2 careful maintenance, Eq. 6.5 Φ3).
  const double L_phi = viaduct ? *std::max_element(one.spans_m.begin(), one.spans_m.end()) : in.determinant_length_m;
  const double Phi = in.maintenance == eurocode::TrackMaintenance::careful ? eurocode::phi_2(L_phi) : eurocode::phi_3(L_phi);
  // EN 1991-2 6.3.3 / 6.8.1: SW/0 on a continuous deck, SW/2 on a line for heavy traffic (not × α).
  std::vector<eurocode::VerticalLoadModel> models{eurocode::load_model_71()};
  if (one.spans_m.size() > 1) models.push_back(eurocode::load_model_sw0());
  if (c.checks.heavy_traffic) models.push_back(eurocode::load_model_sw2());
  DeckTwistPeak out;
  out.Phi = Phi;
  for (const auto& lm : models) {
    const TwistPeak pk = deck_twist_peak(one, e_worst, c.gauge_m, lm, c.checks.lm71_alpha, in.static_step_m);
    if (Phi * pk.twist_mm_per_3m > out.t_mm) {
      out.t_mm = Phi * pk.twist_mm_per_3m, out.from = lm.name;
      out.x_m = pk.x_m + (viaduct ? deck_extents(c.bridge)[static_cast<std::size_t>(d)].x_begin_m : 0.0);
    }
  }
  return out;
}

// deck_twist (and deck_twist_total) of a peak; deck >= 0 names the deck of a viaduct it lies on.
std::vector<eurocode::Verdict> twist_verdicts_of(const Campaign& c, const DeckTwistPeak& pk, double e_worst, int deck,
                                                 const std::string& id_prefix, const std::string& scope) {
  const double t = pk.t_mm;
  const TwistSpeedClass sc = twist_speed_class(c);
  const double v_kmh = sc.v_kmh;
  eurocode::Verdict tv;
  tv.id = id_prefix + "deck_twist";
  tv.quantity = "deck twist t over 3 m: gauge x the deck's rotation over 3 m under " + pk.from + " x Phi x alpha";
  tv.unit = "mm/3m";
  tv.value = t;
  set_twist_limit(tv, twist_limit(c, v_kmh));
  tv.utilisation = t / tv.limit;
  tv.status = t <= tv.limit ? eurocode::CheckStatus::pass : eurocode::CheckStatus::fail;
  tv.clause = "EN 1990 A2.4.4.2.2: t1 4.5 / t2 3.0 / t3 1.5 mm/3m for V <= 120 / 120-200 / > 200 km/h";
  tv.governing = eurocode::GoverningCase(pk.from, sc.v_m_per_s, pk.x_m);
  tv.note = scope + "static: " + pk.from + " (the worst of LM71" + std::string(c.bridge.spans_m.size() > 1 ? ", SW/0" : "") +
            (c.checks.heavy_traffic ? ", SW/2" : "") + ") x alpha " + label(c.checks.lm71_alpha) + " x Phi " + label(pk.Phi) +
            " on the tracks on one side of the axis (sum of |e| = " + label(e_worst) +
            " m: the twist is linear in the torque), " + "gauge s = " + label(c.gauge_m) +
            " m, window from x = " + label(pk.x_m) + " m" + (deck >= 0 ? " on deck " + std::to_string(deck + 1) : std::string()) +
            ", each deck bare on fork supports; speed class from " + sc.from +
            (has_fe_group(c) ? "; the dynamic twist of the FE and interaction groups: deck_twist_dynamic"
                             : "; the dynamic twist is not checked (no FE or interaction group: a modal one does not "
                               "record the twist)");
  std::vector<eurocode::Verdict> out{tv};
  if (c.checks.track_twist_mm_per_3m) {
    eurocode::Verdict tt = tv;
    tt.id = id_prefix + "deck_twist_total";
    tt.quantity = "total twist over 3 m: the track's own (checks.track_twist_mm_per_3m) + the deck's";
    tt.value = *c.checks.track_twist_mm_per_3m + t;
    const std::optional<eurocode::Limit>& given = c.checks.limits.deck_twist_total_mm_per_3m;
    set_twist_limit(tt, given ? TwistLimit{given->value, given->source, true} : TwistLimit{total_mm, twist_source, false});
    tt.utilisation = tt.value / tt.limit;
    tt.status = tt.value <= tt.limit ? eurocode::CheckStatus::pass : eurocode::CheckStatus::fail;
    tt.clause = "EN 1990 A2.4.4.2.2: tT 7.5 mm/3m (the track's twist without traffic plus the deck's)";
    tt.note = scope + "track " + label(*c.checks.track_twist_mm_per_3m) + " + deck " + label(t) + " mm/3m";
    out.push_back(tt);
  }
  return out;
}

// EN 1990 A2.4.4.2.2: the worst twist over the decks and the load models, × Φ ("deck_twist"); a viaduct's
// each deck's too ("bridge/deck<d>/deck_twist", as its other per-deck verdicts).
std::vector<eurocode::Verdict> twist_verdicts(const Prepared& p) {
  const Campaign& c = *p.campaign;
  // The tracks loaded together that twist the deck most: φ is linear in the torque P·e and one placement is
  // the worst for every track (the same influence line × e), so those on one side of the axis, Σe.
  double right = 0.0, left = 0.0;
  for (double e : track_eccentricities_m(c)) (e > 0 ? right : left) += std::abs(e);
  const double e_worst = std::max(right, left);
  const int n = c.bridge.n_decks();
  std::vector<DeckTwistPeak> peaks;
  int worst = 0;
  for (int d = 0; d < n; ++d) {
    peaks.push_back(deck_twist_of(c, d, e_worst));
    if (peaks.back().t_mm > peaks[static_cast<std::size_t>(worst)].t_mm) worst = d;
  }
  std::vector<eurocode::Verdict> out =
      twist_verdicts_of(c, peaks[static_cast<std::size_t>(worst)], e_worst, n > 1 ? worst : -1, "", "");
  if (n > 1)
    for (int d = 0; d < n; ++d)
      for (auto& v : twist_verdicts_of(c, peaks[static_cast<std::size_t>(d)], e_worst, d,
                                       "bridge/deck" + std::to_string(d + 1) + "/", "deck " + std::to_string(d + 1) + " alone: "))
        out.push_back(std::move(v));
  return out;
}

// EN 1991-2 Fig. 6.9: n_T > 1.2 n0, the deck's lowest torsional mode (most of its energy in the deck's twist)
// of the FE model m (the first track loading it), against n0 of its bending (with the track's mass).
eurocode::Verdict torsional_frequency_verdict(const StructureModel& m, double n0_hz) {
  const int n = std::min(24, m.n_dofs() - 1);
  const ModalResult modes = compute_modes(m.stiffness(), m.mass(), n);
  eurocode::Verdict v;
  v.id = "torsional_frequency";
  v.quantity = "lowest torsional frequency n_T against 1.2 n0 (Fig. 6.9's torsion box)";
  v.unit = "Hz";
  v.limit = torsion_ratio * n0_hz;
  v.clause = "EN 1991-2 6.4.4 Fig. 6.9: n_T > 1.2 n0, else a dynamic analysis including torsion";
  v.limit_unverified = false;
  v.limit_source = "EN 1991-2 Fig. 6.9 (fact sheet [Vs])";
  v.status = eurocode::CheckStatus::info;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(k);
    if (m.deck_twist_mass().rows() > 0 && phi.dot(m.deck_twist_mass() * phi) > 0.5) {
      v.value = modes.frequencies_hz[k];
      v.utilisation = v.limit / v.value;
      v.note = "n_T = " + label(v.value) + " Hz (mode " + std::to_string(k + 1) + " of the FE model), n0 = " + label(n0_hz) +
               " Hz: " +
               (v.value > v.limit ? "n_T > 1.2 n0" : "n_T <= 1.2 n0, Fig. 6.9 asks for a dynamic analysis including torsion") +
               "; this campaign's FE and modal groups include the torsion (w + e·phi under every track) either way";
      return v;
    }
  }
  v.has_value = false;
  v.note = "no torsional mode among the FE model's lowest " + std::to_string(n) + " (up to " +
           label(modes.frequencies_hz.back()) + " Hz): n_T is higher" +
           (modes.frequencies_hz.back() > v.limit ? ", above 1.2 n0" : "");
  return v;
}

// A viaduct's: each deck alone under the same track as the FE model (the first track loading it), against
// its own n0 (Campaign::deck_n0_hz), "bridge/deck<d>/torsional_frequency".
std::vector<eurocode::Verdict> deck_torsional_frequency_verdicts(const Prepared& p) {
  const Campaign& c = *p.campaign;
  std::vector<eurocode::Verdict> out;
  if (c.bridge.n_decks() < 2) return out;
  const StructureModel& chain = p.fe_of(0);
  for (int d = 0; d < c.bridge.n_decks() && d < static_cast<int>(c.deck_n0_hz.size()); ++d) {
    const StructureModel one = StructureModel::build(deck_alone(chain.bridge_input(), d), chain.track_input());
    eurocode::Verdict v = torsional_frequency_verdict(one, c.deck_n0_hz[static_cast<std::size_t>(d)]);
    v.id = "bridge/deck" + std::to_string(d + 1) + "/" + v.id;
    v.note = "deck " + std::to_string(d + 1) + " alone: " + v.note;
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace

eurocode::Verdict dynamic_twist_verdict(const Prepared& p, double twist_m, std::optional<eurocode::GoverningCase> governing) {
  const Campaign& c = *p.campaign;
  const TwistSpeedClass sc = twist_speed_class(c);
  eurocode::Verdict v;
  v.id = "deck_twist_dynamic";
  v.quantity =
      "deck twist t over 3 m from the dynamic analysis: the rails' level difference over 3 m under the loaded "
      "track, max over the passage";
  v.unit = "mm/3m";
  v.value = twist_m * 1e3;
  set_twist_limit(v, twist_limit(c, sc.v_kmh));
  v.utilisation = v.value / v.limit;
  v.status = v.value <= v.limit ? eurocode::CheckStatus::pass : eurocode::CheckStatus::fail;
  v.clause = "EN 1990 A2.4.4.2.2: t1 4.5 / t2 3.0 / t3 1.5 mm/3m for V <= 120 / 120-200 / > 200 km/h";
  v.governing = std::move(governing);
  v.note = "statistic " + c.checks.statistic.name + " over realisations of gauge s = " + label(c.gauge_m) +
           " m x max |phi(x + 3 m) - phi(x)| over the passage and every 3 m window on one deck (w + e·phi at the two "
           "rails), the FE and interaction groups' trains as run (no Phi, no alpha), each track loaded in turn; "
           "speed class from " +
           sc.from + "; modal groups do not record it";
  return v;
}

eurocode::Verdict dynamic_twist_not_checked(const Prepared& p) {
  eurocode::Verdict v = dynamic_twist_verdict(p, 0.0, std::nullopt);
  v.status = eurocode::CheckStatus::not_checked;
  v.has_value = false;
  v.value = 0.0;
  v.utilisation = 0.0;
  v.note = std::string("EN 1990 A2.4.4.2.2(1) asks the twist under LM71 x Phi x alpha (deck_twist) and under HSLM: ") +
           (has_fe_group(*p.campaign) ? "no FE or interaction case recorded a twist (their cases did not run)"
                                      : "no FE or interaction group runs (modal groups do not record the twist); add a "
                                        "\"moving_forces\" group of the HSLM trains");
  return v;
}

std::string hslm_trains_without_twist(const Campaign& c) {
  // Each HSLM train's speeds in the FE and interaction groups (any track), then every (train, speed) of a
  // modal group looked up among them: a train run as moving forces at one speed and modally over the range
  // has no twist at its other speeds (its torsional resonances among them).
  auto hslm = [](const TrainEntry& t) { return t.name.rfind("HSLM", 0) == 0; };
  std::map<std::string, std::vector<double>> with_twist;
  for (const TrainGroup& g : c.groups)
    if (g.solver != GroupSolver::modal)
      for (const TrainEntry& t : g.trains)
        if (hslm(t)) with_twist[t.name].insert(with_twist[t.name].end(), g.speeds_m_per_s.begin(), g.speeds_m_per_s.end());
  auto recorded = [&](const std::string& train, double v) {
    const auto it = with_twist.find(train);
    return it != with_twist.end() &&
           std::any_of(it->second.begin(), it->second.end(), [v](double w) { return std::abs(w - v) <= 1e-9 * v; });
  };
  std::vector<std::string> missing;  // in the campaign's order
  for (const TrainGroup& g : c.groups)
    if (g.solver == GroupSolver::modal)
      for (const TrainEntry& t : g.trains)
        if (hslm(t) && std::find(missing.begin(), missing.end(), t.name) == missing.end() &&
            std::any_of(g.speeds_m_per_s.begin(), g.speeds_m_per_s.end(), [&](double v) { return !recorded(t.name, v); }))
          missing.push_back(t.name);
  std::string out;
  for (const std::string& n : missing) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void require_hslm_twist(const Campaign& c, eurocode::Verdict& v, nlohmann::json& summary) {
  const std::string missing = hslm_trains_without_twist(c);
  if (missing.empty() || v.status != eurocode::CheckStatus::pass) return;
  v.status = eurocode::CheckStatus::incomplete;
  const std::string why = missing + " ran on the modal solver only (at some or all of its speeds), which records no " +
                          "twist: the dynamic twist under HSLM (EN 1990 A2.4.4.2.2(1)) was not computed there; run them in a " +
                          "\"moving_forces\" group at the same speeds";
  v.note += "; " + why;
  summary["warnings"].push_back({{"scope", "deck_twist_dynamic"}, {"message", "deck_twist_dynamic cannot pass: " + why}});
}

namespace {

// The worst L/600 of one deck (bare, fork supports) under LM71 x Phi x alpha on each track in turn, read
// under it (w + e·phi) at every interior node; best_track −1 where there is no interior node.
struct DeflectionUnderTrack {
  eurocode::Verdict verdict;
  int track = -1;
};
DeflectionUnderTrack worst_deflection_under_tracks(const Campaign& c, const BridgeInput& given, double Phi,
                                                   const eurocode::DesignCheckInput& in) {
  const eurocode::VerticalLoadModel lm71 = eurocode::load_model_71();
  const std::vector<double> ecc = track_eccentricities_m(c);
  DeflectionUnderTrack best;
  for (std::size_t k = 0; k < ecc.size(); ++k) {
    BridgeInput b = given;
    b.track_eccentricity_m = {ecc[k]};
    b.loaded_track = 0;
    const StructureModel m = StructureModel::build(b, std::nullopt);
    const BeamMesh& beam = m.bridge_beam();
    const std::vector<double>& xs = beam.node_x;
    LdltFactor chol(m.stiffness(), FillOrdering::amd, "deflection_under_tracks: K");
    // Influence lines of w + e·φ at every interior node from a unit load on the track at every node.
    std::vector<std::vector<double>> y(xs.size(), std::vector<double>(xs.size(), 0.0));
    Eigen::VectorXd f(m.n_dofs()), u(m.n_dofs());
    for (std::size_t i = 0; i < xs.size(); ++i) {
      f.setZero();
      add_axle_loads(m, {{0.0, 1.0}}, xs[i], f);
      chol.solve(f, u);
      for (std::size_t j = 1; j + 1 < xs.size(); ++j)
        y[j][i] = beam_field_at(beam, xs[j], BeamField::displacement).evaluate(u) + twist_at(beam, xs[j], ecc[k]).evaluate(u);
    }
    for (std::size_t j = 1; j + 1 < xs.size(); ++j) {
      std::vector<eurocode::InfluenceKnot> line(xs.size());
      for (std::size_t i = 0; i < xs.size(); ++i) line[i] = {xs[i], y[j][i]};
      const double d = Phi * in.lm71_alpha *
                       std::max(eurocode::max_load_effect(line, lm71, 1.0, in.static_step_m),
                                eurocode::max_load_effect(line, lm71, -1.0, in.static_step_m));
      double start = 0.0, span = given.spans_m.back();
      for (double Ls : given.spans_m) {
        if (xs[j] <= start + Ls + 1e-9) {
          span = Ls;
          break;
        }
        start += Ls;
      }
      eurocode::Verdict vd =
          eurocode::check_vertical_deflection(d, span, eurocode::GoverningCase{"LM71", 0.0, xs[j]}, c.checks.limits);
      if (best.track < 0 || vd.utilisation > best.verdict.utilisation)
        best.verdict = std::move(vd), best.track = static_cast<int>(k);
    }
  }
  return best;
}

// Puts the worst under the tracks in place of the axis' verdict *it where it is larger; x_shift_m moves its
// governing x from the deck's own axis to the line's (a viaduct's deck), where names the deck.
void replace_by_deflection_under_tracks(const Campaign& c, std::vector<eurocode::Verdict>::iterator it, DeflectionUnderTrack best,
                                        double Phi, double lm71_alpha, double x_shift_m, const std::string& where) {
  if (best.track < 0 || !(best.verdict.utilisation > it->utilisation)) {
    it->note += "; a deck with torsion: w + e·phi under each track (LM71 on it) reads no more than the axis" + where;
    return;
  }
  const std::vector<double> ecc = track_eccentricities_m(c);
  eurocode::Verdict& v = best.verdict;
  v.id = it->id;
  if (v.governing && v.governing->x_m) *v.governing->x_m += x_shift_m;
  if (it->governing && v.governing) v.governing->variant = it->governing->variant;
  v.note = "LM71 x alpha = " + label(lm71_alpha) + " x Phi = " + label(Phi) +
           ", static, on one track at a time, read under it (w + e·phi, a deck with torsion): governs under track " +
           std::to_string(best.track) + " (e = " + label(ecc[static_cast<std::size_t>(best.track)]) + " m), the axis read " +
           label(it->value) + " m" + where;
  *it = std::move(v);
}

}  // namespace

void deflection_under_tracks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts) {
  const Campaign& c = *p.campaign;
  if (!c.bridge.has_torsion()) return;
  auto find = [&](const std::string& id) {
    return std::find_if(verdicts.begin(), verdicts.end(), [&](const eurocode::Verdict& vd) { return vd.id == id; });
  };
  if (c.bridge.n_decks() > 1) {
    // A viaduct (lm71_viaduct_checks): each deck alone, bare, its own Phi (its longest span), every bridge variant.
    const std::vector<DeckExtent> decks = deck_extents(c.bridge);
    for (int v = 0; v < static_cast<int>(c.variants.size()); ++v)
      for (int d = 0; d < c.bridge.n_decks(); ++d) {
        const auto it = find((v == 0 ? "bridge/" : "bridge@" + c.variants[static_cast<std::size_t>(v)].name + "/") + "deck" +
                             std::to_string(d + 1) + "/vertical_deflection");
        if (it == verdicts.end() || !it->has_value) continue;  // no section on it: not_checked already
        const eurocode::DesignCheckInput in = deck_check_input(c, d);
        const double Phi = in.maintenance == eurocode::TrackMaintenance::careful
                               ? eurocode::phi_2(in.determinant_length_m)   // EN 1991-2 Eq. (6.4)
                               : eurocode::phi_3(in.determinant_length_m);  // EN 1991-2 Eq. (6.5)
        replace_by_deflection_under_tracks(c, it, worst_deflection_under_tracks(c, deck_alone(variant_bridge(c, v), d), Phi, in),
                                           Phi, in.lm71_alpha, decks[static_cast<std::size_t>(d)].x_begin_m,
                                           "; deck " + std::to_string(d + 1) + " alone");
      }
    return;
  }
  const eurocode::DesignCheckInput in = design_check_input(c);
  const double Phi = in.maintenance == eurocode::TrackMaintenance::careful ? eurocode::phi_2(in.determinant_length_m)
                                                                           : eurocode::phi_3(in.determinant_length_m);
  for (int v = 0; v < static_cast<int>(c.variants.size()); ++v) {
    const std::string id = (v == 0 ? "bridge/" : "bridge@" + c.variants[static_cast<std::size_t>(v)].name + "/") +
                           std::string("vertical_deflection");
    const auto it = find(id);
    if (it == verdicts.end()) continue;
    replace_by_deflection_under_tracks(c, it, worst_deflection_under_tracks(c, variant_bridge(c, v), Phi, in), Phi, in.lm71_alpha,
                                       0.0, "");
  }
}

std::vector<eurocode::Verdict> torsion_verdicts(const Prepared& p) {
  if (!p.campaign->bridge.has_torsion()) return {};
  std::vector<eurocode::Verdict> out = twist_verdicts(p);
  out.push_back(torsional_frequency_verdict(p.fe_of(0), p.campaign->n0_hz));
  for (auto& v : deck_torsional_frequency_verdicts(p)) out.push_back(std::move(v));
  return out;
}

}  // namespace viaduct::campaigns
