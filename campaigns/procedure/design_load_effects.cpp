// EN 1991-2 Eq. (6.15)'s design load effects per deck section (campaigns/procedure/design_load_effects.hpp).
#include "campaigns/procedure/design_load_effects.hpp"

#include <algorithm>
#include <cmath>

#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/procedure/dynamic_factors.hpp"
#include "engine/passage.hpp"
#include "engine/train_model.hpp"  // standard_gravity
#include "eurocode/checks.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/static_load_models.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

namespace {

// Which effect of a dynamic_factors train entry: its list ("sections" or "supports"), its static reference,
// its φ'dyn per speed, the output's keys; `smallest`: a support's uplift (the static reference < 0, the most
// negative value governs) rather than the largest positive effect.
struct TrainEffect {
  const char *list_key, *static_key, *phi_key, *value_key, *static_out_key;
  bool smallest = false;
};

// The trains' side of Eq. (6.15) at x: over the nominal groups' trains and speeds the most unfavourable
// (1 + φ'dyn + φ''/2)·S_train, φ'' from EN 1991-2 Annex C at the speed. A viaduct's deck (deck ≥ 0, issue
// 39): φ'' with the deck's own n0 (the entry's deck_n0_hz) and L_Φ; its sections and supports matched by x.
json train_design_effect(const Campaign& c, const json& dynamic_factors, double x, double L_phi, int deck, const TrainEffect& e) {
  json best;  // null: no group has a dynamic value here
  for (const json& g : dynamic_factors) {
    const std::size_t k_n0 = deck < 0 ? 0 : static_cast<std::size_t>(deck);
    const json n0s = deck < 0 ? json::array({g.value("n0_hz", json())}) : g.value("deck_n0_hz", json::array());
    const json n0_of = k_n0 < n0s.size() ? n0s[k_n0] : json();
    if (!n0_of.is_number()) continue;
    const auto group = std::find_if(c.groups.begin(), c.groups.end(), [&](const TrainGroup& t) { return t.name == g["group"]; });
    if (group == c.groups.end() || group->variant != 0 || group->run >= 0) continue;  // the nominal bridge's groups
    const double n0 = n0_of.get<double>();
    for (const json& t : g["trains"]) {
      if (!t.contains(e.list_key)) continue;  // a store of before: no supports
      for (const json& s : t[e.list_key]) {
        if (std::abs(s["x_m"].get<double>() - x) > 1e-9 * std::max(1.0, x) || !s.contains(e.phi_key)) continue;
        const double stat = s[e.static_key].get<double>();
        if (e.smallest ? !(stat < 0) : !(stat > 0)) continue;
        const json& phi = s[e.phi_key];
        for (std::size_t k = 0; k < phi.size() && k < g["speeds_kmh"].size(); ++k) {
          if (!phi[k].is_number()) continue;  // a failed case
          const double v_kmh = g["speeds_kmh"][k].get<double>();
          const double pp = eurocode::phi_double_prime(v_kmh / 3.6, L_phi, n0);  // EN 1991-2 Annex C
          const double value = (1.0 + phi[k].get<double>() + 0.5 * pp) * stat;   // EN 1991-2 Eq. (6.15)
          const bool worse =
              best.is_null() || (e.smallest ? value < best[e.value_key].get<double>() : value > best[e.value_key].get<double>());
          if (worse)
            best = {{e.value_key, value}, {"group", g["group"]},    {"train", t["train"]},   {"speed_kmh", v_kmh},
                    {"phi_dyn", phi[k]},  {"phi_double_prime", pp}, {e.static_out_key, stat}};
        }
      }
    }
  }
  return best;
}

json train_design_moment(const Campaign& c, const json& dynamic_factors, double x, double L_phi, int deck) {
  return train_design_effect(c, dynamic_factors, x, L_phi, deck,
                             {"sections", "static_M_Nm", "phi_dyn_M", "moment_Nm", "static_M_Nm"});
}

}  // namespace

// Issue 39 item 3: the trains' side of Eq. (6.15) for |V| at a section, as train_design_moment's for |M|:
// max over the nominal groups' trains and speeds of (1 + φ'dyn + φ''/2)·V_train, φ'dyn from phi_dyn_V.
json train_design_shear(const Campaign& c, const json& dynamic_factors, double x, double L_phi, int deck) {
  return train_design_effect(c, dynamic_factors, x, L_phi, deck,
                             {"sections", "static_V_N", "phi_dyn_V", "shear_N", "static_V_N"});
}

// The same for the reaction of the support at x: its largest (φ'dyn of R_max over the train's static
// R_max > 0) or, uplift, its smallest ((1 + φ'dyn + φ''/2)·R_min where the train's static R_min < 0, the
// most negative governing). Matched by x, so a viaduct's deck needs only its supports' entries.
json train_design_reaction(const Campaign& c, const json& dynamic_factors, double x, double L_phi, bool smallest, int deck) {
  if (smallest)
    return train_design_effect(c, dynamic_factors, x, L_phi, deck,
                               {"supports", "static_R_min_N", "phi_dyn_R_min", "reaction_N", "static_R_N", true});
  return train_design_effect(c, dynamic_factors, x, L_phi, deck,
                             {"supports", "static_R_max_N", "phi_dyn_R_max", "reaction_N", "static_R_N", false});
}

namespace {

// The permanent load's reactions (supports_of order, N, upward positive) for the bearing uplift: g × the
// deck's mass per metre in the model (the bare deck's: the structure with the track's mass, per span or
// segment), static on the deck alone, as point loads at the middles of strips of at most 0.05 m (exact for
// a simply supported deck's straight influence line, (0.05 m / L)² off on a continuous one's).
std::vector<double> dle_permanent_reactions(const StructureModel& model, const BridgeInput& one) {
  std::vector<DeckLoad> loads;
  double x = 0.0;
  for (std::size_t s = 0; s < one.spans_m.size(); ++s) {
    const std::vector<SpanSegment> pieces = s < one.segments.size() && !one.segments[s].empty()
                                                ? one.segments[s]
                                                : std::vector<SpanSegment>{{one.spans_m[s], one.EI_Nm2[s], one.mass_kg_per_m[s]}};
    for (const SpanSegment& piece : pieces) {
      const int n = std::max(1, static_cast<int>(std::ceil(piece.length_m / 0.05)));
      const double h = piece.length_m / n;
      for (int i = 0; i < n; ++i) loads.push_back({x + (i + 0.5) * h, piece.mass_kg_per_m * standard_gravity * h});
      x += piece.length_m;
    }
  }
  std::vector<Axle> axles;  // the strips as one standing train, its lead at the deck's end
  for (const DeckLoad& l : loads) axles.push_back({x - l.x_m, l.load_N});
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.n_dofs());
  add_axle_loads(model, axles, x, f);
  return model.support_reactions(static_displacement(model, f), loads);
}

// The most negative dynamic reaction a nominal group's train recorded at the support x (dynamic_R_min_N at
// any speed: a simply supported deck's free vibration after the train, outside Eq. 6.15), with where; null
// if none.
json dle_dynamic_minimum(const Campaign& c, const json& dynamic_factors, double x) {
  json best;
  for (const json& g : dynamic_factors) {
    const auto group = std::find_if(c.groups.begin(), c.groups.end(), [&](const TrainGroup& t) { return t.name == g["group"]; });
    if (group == c.groups.end() || group->variant != 0 || group->run >= 0) continue;  // the nominal bridge's groups
    for (const json& t : g["trains"])
      for (const json& s : t.value("supports", json::array())) {
        if (std::abs(s["x_m"].get<double>() - x) > 1e-9 * std::max(1.0, x)) continue;
        const json& mins = s["dynamic_R_min_N"];
        for (std::size_t k = 0; k < mins.size() && k < g["speeds_kmh"].size(); ++k)
          if (mins[k].is_number() && (best.is_null() || mins[k].get<double>() < best["reaction_N"].get<double>()))
            best = {{"reaction_N", mins[k]}, {"group", g["group"]}, {"train", t["train"]}, {"speed_kmh", g["speeds_kmh"][k]}};
      }
  }
  return best;
}

// A bearing's uplift (issue 39): the permanent reaction against the most unfavourable minimum of the traffic
// (the design minimum of Eq. 6.15 / Φ × the models, and the trains' dynamic minima as recorded).
json dle_bearing_uplift(double permanent_N, double design_min_N, const std::string& design_from, const json& dynamic_min) {
  double traffic = std::min(0.0, design_min_N);
  std::string from = design_min_N < 0 ? design_from + " (design minimum)" : "no uplift of the traffic";
  if (dynamic_min.is_object() && dynamic_min["reaction_N"].get<double>() < traffic) {
    traffic = dynamic_min["reaction_N"].get<double>();
    from = dynamic_min["group"].get<std::string>() + "/" + dynamic_min["train"].get<std::string>() + " at " +
           label(dynamic_min["speed_kmh"].get<double>()) + " km/h (dynamic minimum)";
  }
  return {{"permanent_reaction_N", permanent_N},
          {"traffic_min_N", traffic},
          {"traffic_min_from", from},
          {"net_min_N", permanent_N + traffic},
          {"uplift", permanent_N + traffic < 0}};
}

json models_json(const std::vector<eurocode::StaticLoadEffects>& fx, std::size_t k, double Phi, bool section) {
  json out = json::object();
  for (const eurocode::StaticLoadEffects& e : fx) {
    if (section) {
      const eurocode::SectionLoadEffects& s = e.sections[k];
      out[e.model] = {{"sagging_moment_Nm", Phi * s.sagging_moment_Nm},
                      {"hogging_moment_Nm", Phi * s.hogging_moment_Nm},
                      {"shear_N", Phi * s.shear_N},
                      {"alpha", e.alpha}};
    } else {
      const eurocode::SupportLoadEffects& s = e.supports[k];
      out[e.model] = {{"reaction_max_N", Phi * s.reaction_max_N}, {"reaction_min_N", Phi * s.reaction_min_N}, {"alpha", e.alpha}};
    }
  }
  return out;
}

}  // namespace

json design_load_effects_json(const Prepared& p, const json& dynamic_factors) {
  const Campaign& c = *p.campaign;
  const eurocode::DesignCheckInput in = design_check_input(c);
  const std::vector<DeckExtent> decks = deck_extents(c.bridge);
  const bool viaduct = decks.size() > 1;
  json out_decks = json::array();
  json worst_uplift;  // the support of least net minimum reaction
  for (std::size_t d = 0; d < decks.size(); ++d) {
    const DeckExtent& e = decks[d];
    const BridgeInput one = viaduct ? deck_alone(p.bare_of(0).bridge_input(), static_cast<int>(d)) : p.bare_of(0).bridge_input();
    // L_Φ: the campaign's (single deck) or the deck's longest span (a viaduct, as its LM71 checks).
    const double L_phi = viaduct ? *std::max_element(one.spans_m.begin(), one.spans_m.end()) : in.determinant_length_m;
    const double Phi = in.maintenance == eurocode::TrackMaintenance::careful ? eurocode::phi_2(L_phi)   // EN 1991-2 Eq. (6.4)
                                                                             : eurocode::phi_3(L_phi);  // EN 1991-2 Eq. (6.5)
    std::vector<double> local;
    for (double x : c.outputs.sections_m)
      if (x >= e.x_begin_m - 1e-9 && x <= e.x_end_m + 1e-9) local.push_back(x - e.x_begin_m);
    // EN 1991-2 6.3.3 / 6.8.1: SW/0 on a continuous deck, SW/2 on a line for heavy traffic.
    std::vector<eurocode::VerticalLoadModel> models{eurocode::load_model_71()};
    if (one.spans_m.size() > 1) models.push_back(eurocode::load_model_sw0());
    if (c.checks.heavy_traffic) models.push_back(eurocode::load_model_sw2());
    const StructureModel model = StructureModel::build(one, std::nullopt);
    std::vector<eurocode::StaticLoadEffects> fx;
    for (const auto& m : models)
      fx.push_back(eurocode::static_load_effects(model, local, m, c.checks.lm71_alpha, in.static_step_m));
    json sections = json::array();
    for (std::size_t k = 0; k < local.size(); ++k) {
      const double x = local[k] + e.x_begin_m;
      json st = models_json(fx, k, Phi, true);
      double M_static = 0.0, V_static = 0.0;
      std::string M_from, V_from;
      for (auto it = st.begin(); it != st.end(); ++it) {
        const double m = std::max((*it)["sagging_moment_Nm"].get<double>(), (*it)["hogging_moment_Nm"].get<double>());
        if (m > M_static) M_static = m, M_from = it.key();
        if ((*it)["shear_N"].get<double>() > V_static) V_static = (*it)["shear_N"].get<double>(), V_from = it.key();
      }
      const json train = train_design_moment(c, dynamic_factors, x, L_phi, viaduct ? static_cast<int>(d) : -1);
      // Issue 39 item 3: the design shear as the moment (a viaduct's deck: its own factors, n0 and L_Φ).
      const json train_V = train_design_shear(c, dynamic_factors, x, L_phi, viaduct ? static_cast<int>(d) : -1);
      json design = {{"shear_static_models_N", V_static}};
      if (train_V.is_null()) {
        design["shear_N"] = nullptr;
        design["shear_note"] = "no group recorded a dynamic shear with a static reference here";
      } else {
        const bool trains_govern = train_V["shear_N"].get<double>() > V_static;
        design["shear_N"] = std::max(train_V["shear_N"].get<double>(), V_static);
        design["shear_governed_by"] =
            trains_govern ? train_V["group"].get<std::string>() + "/" + train_V["train"].get<std::string>() : V_from + " x Phi";
      }
      if (train.is_null()) {
        design["moment_Nm"] = nullptr;
        design["moment_note"] = "no group recorded a dynamic moment with a static reference here";
      } else {
        const bool trains_govern = train["moment_Nm"].get<double>() > M_static;
        design["moment_Nm"] = std::max(train["moment_Nm"].get<double>(), M_static);
        design["moment_governed_by"] =
            trains_govern ? train["group"].get<std::string>() + "/" + train["train"].get<std::string>() : M_from + " x Phi";
      }
      sections.push_back({{"x_m", x},
                          {"static", st},
                          {"trains", train},
                          {"trains_shear", train_V},
                          {"static_moment_Nm", M_static},
                          {"static_moment_from", M_from},
                          {"design", design},
                          {"status", train.is_null() ? "not_checked" : "info"}});
    }
    json supports = json::array();
    const std::vector<BridgeSupport> sup = supports_of(one);
    const std::vector<double> permanent = dle_permanent_reactions(model, one);
    for (std::size_t k = 0; k < sup.size(); ++k) {
      json st = models_json(fx, k, Phi, false);
      double R_max = 0.0, R_min = 0.0;
      std::string max_from, min_from;
      for (auto it = st.begin(); it != st.end(); ++it) {
        if ((*it)["reaction_max_N"].get<double>() > R_max) R_max = (*it)["reaction_max_N"].get<double>(), max_from = it.key();
        if ((*it)["reaction_min_N"].get<double>() < R_min) R_min = (*it)["reaction_min_N"].get<double>(), min_from = it.key();
      }
      const double x = sup[k].x_m + e.x_begin_m;
      // Issue 39 item 3: the design reactions, the greater of the trains' Eq. (6.15) and Φ × the models.
      const int deck = viaduct ? static_cast<int>(d) : -1;
      const json train_max = train_design_reaction(c, dynamic_factors, x, L_phi, false, deck);
      const json train_min = train_design_reaction(c, dynamic_factors, x, L_phi, true, deck);
      json design;  // null: no group recorded a dynamic reaction here
      if (!train_max.is_null()) {
        const bool max_trains = train_max["reaction_N"].get<double>() > R_max;
        const bool min_trains = !train_min.is_null() && train_min["reaction_N"].get<double>() < R_min;
        const double d_min = min_trains ? train_min["reaction_N"].get<double>() : R_min;
        design = {{"reaction_max_N", std::max(train_max["reaction_N"].get<double>(), R_max)},
                  {"reaction_max_governed_by",
                   max_trains ? train_max["group"].get<std::string>() + "/" + train_max["train"].get<std::string>()
                              : max_from + " x Phi"},
                  {"reaction_min_N", d_min},
                  {"reaction_min_governed_by",
                   min_trains ? train_min["group"].get<std::string>() + "/" + train_min["train"].get<std::string>()
                              : (R_min < 0 ? min_from + " x Phi" : "no uplift")},
                  {"uplift", d_min < 0}};
      }
      const json uplift = design.is_null() ? dle_bearing_uplift(permanent[k], R_min, R_min < 0 ? min_from + " x Phi" : "",
                                                                dle_dynamic_minimum(c, dynamic_factors, x))
                                           : dle_bearing_uplift(permanent[k], design["reaction_min_N"].get<double>(),
                                                                design["reaction_min_governed_by"].get<std::string>(),
                                                                dle_dynamic_minimum(c, dynamic_factors, x));
      if (worst_uplift.is_null() || uplift["net_min_N"].get<double>() < worst_uplift["net_min_N"].get<double>()) {
        worst_uplift = uplift;
        worst_uplift["deck"] = d + 1;
        worst_uplift["x_m"] = x;
      }
      supports.push_back({{"x_m", x},
                          {"permanent_reaction_N", permanent[k]},
                          {"bearing_uplift", uplift},
                          {"static", st},
                          {"reaction_max_N", R_max},
                          {"reaction_min_N", R_min},
                          {"uplift", R_min < 0},
                          {"trains_max", train_max},
                          {"trains_min", train_min},
                          {"design", design},
                          {"note", design.is_null() ? "live load alone (no permanent load); no group recorded a "
                                                      "dynamic reaction with a static reference here"
                                                    : "live load alone (no permanent load): the bearing's design takes the "
                                                      "permanent load with it; a train's min enters Eq. (6.15) where its "
                                                      "static reaction is an uplift (continuous decks)"}});
    }
    json names = json::array();
    for (const auto& m : models) names.push_back(m.name);
    out_decks.push_back({{"deck", d + 1},
                         {"x_begin_m", e.x_begin_m},
                         {"x_end_m", e.x_end_m},
                         {"determinant_length_m", L_phi},
                         {"Phi", Phi},
                         {"alpha", c.checks.lm71_alpha},
                         {"load_models", names},
                         {"sections", sections},
                         {"supports", supports}});
  }
  return {{"clause", "EN 1991-2 6.4.6.5(3) Eq. (6.15); load models EN 1991-2 6.3.2, 6.3.3; Phi 6.4.5.2"},
          {"status", "info"},
          {"note",
           "design value = the greater of (1 + phi'dyn + phi''/2) x the train's static effect and Phi x (LM71, SW/0 "
           "on continuous decks, SW/2 for heavy traffic) x alpha (SW/2 not x alpha); static models on each bare deck "
           "alone, magnitudes; informative (it selects the governing effect, no pass/fail)"},
          {"decks", out_decks},
          {"bearing_uplift",
           {{"status", "info"},
            {"worst", worst_uplift},
            {"uplift", worst_uplift.is_object() && worst_uplift["uplift"].get<bool>()},
            {"note",
             "min(R_permanent + R_traffic) >= 0 at every bearing: R_permanent = g x the deck's mass per metre in the "
             "model (the structure with the track's), static on each bare deck alone; R_traffic the most unfavourable "
             "minimum of the design reaction (Eq. 6.15, Phi x the models) and of the trains' dynamic minima as recorded "
             "(a deck's free vibration after the train); characteristic values, no partial factors: the bearing's "
             "design applies its own partial factors"}}}};
}

}  // namespace viaduct::campaigns
