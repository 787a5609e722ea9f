#include "campaigns/procedure/lateral_verdicts.hpp"

#include <algorithm>
#include <string>

#include "engine/lateral.hpp"
#include "eurocode/lateral_checks.hpp"
#include "input/json_input.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

namespace {
// In place of the planar model's two lateral entries, where the first stood.
void replace_planar_lateral_entries(std::vector<eurocode::Verdict>& verdicts, const std::vector<eurocode::Verdict>& out) {
  auto planar = [](const eurocode::Verdict& v) {
    return v.status == eurocode::CheckStatus::not_checkable_in_planar_model &&
           (v.id == "lateral_frequency" || v.id == "transverse_deflection");
  };
  auto at = std::find_if(verdicts.begin(), verdicts.end(), planar);
  const std::ptrdiff_t pos = at - verdicts.begin();
  verdicts.erase(std::remove_if(verdicts.begin(), verdicts.end(), planar), verdicts.end());
  verdicts.insert(verdicts.begin() + std::min<std::ptrdiff_t>(pos, static_cast<std::ptrdiff_t>(verdicts.size())), out.begin(),
                  out.end());
}

// A deck with torsion but no EI_lateral_Nm2 (issue 40): the model is no longer planar, so the lateral checks
// are inputs missing, not beyond the model: not_checked, the note naming the keys that make them.
std::vector<eurocode::Verdict> lateral_inputs_missing(const Campaign& c) {
  const bool multi = c.bridge.n_decks() > 1;
  eurocode::Verdict f;
  f.id = "lateral_frequency";
  f.quantity = "first lateral natural frequency of the span";
  f.unit = "Hz";
  f.clause = "EN 1990 A2.4.4.2.4(3)";
  f.status = eurocode::CheckStatus::not_checked;
  f.has_value = false;
  f.limit_unverified = true;
  f.note =
      "no bridge.EI_lateral_Nm2: give the deck's lateral bending stiffness (one per span) and limits.lateral_frequency_hz "
      "with its source to check it";
  eurocode::Verdict t;
  t.id = "transverse_deflection";
  t.quantity = "change of angle and radius of curvature of the deck in plan";
  t.unit = "rad, m";
  t.clause = "EN 1990 A2.4.4.2.4(2), Table A2.8";
  t.status = eurocode::CheckStatus::not_checked;
  t.has_value = false;
  t.limit_unverified = true;
  t.note = std::string(
               "no bridge.EI_lateral_Nm2: give the deck's lateral bending stiffness (one per span), the lateral "
               "actions (checks.lateral_actions) and limits.transverse_angle_rad and limits.") +
           (multi ? "transverse_radius_multi_deck_m" : "transverse_radius_single_deck_m") + " with their sources to check it";
  return {f, t};
}
}  // namespace

void lateral_verdicts(const Campaign& c, std::vector<eurocode::Verdict>& verdicts, json& j) {
  if (!c.bridge.has_lateral()) {
    if (c.bridge.has_torsion()) replace_planar_lateral_entries(verdicts, lateral_inputs_missing(c));
    return;
  }
  const BridgeInput lateral = lateral_beam(c.bridge, c.track_mass_on_deck_kg_per_m);
  const int n = lateral.n_decks();
  const bool viaduct = n > 1;
  auto deck_id = [&](int d, const std::string& id) { return viaduct ? "bridge/deck" + std::to_string(d + 1) + "/" + id : id; };
  std::optional<double> line_kmh;
  if (c.checks.line_speed_m_per_s) line_kmh = *c.checks.line_speed_m_per_s * 3.6;
  else if (c.speeds_line_speed_m_per_s) line_kmh = *c.speeds_line_speed_m_per_s * 3.6;
  const std::string row = line_kmh ? "; line speed " + format_number(*line_kmh) + " km/h: Table A2.8's row " +
                                         eurocode::table_a2_8_speed_class(*line_kmh)
                                   : std::string("; no line speed given: the limits' row of Table A2.8 is the campaign's choice");

  std::vector<eurocode::Verdict> out;
  json lat = {{"assumptions",
               "straight deck, shear centre on its axis: lateral bending decoupled from vertical bending and torsion; "
               "laterally restrained and free to rotate in plan at every bearing; mass with the track's"},
              {"decks", json::array()}};
  const std::vector<std::vector<double>> f = deck_lateral_frequencies_hz(lateral, 1);
  for (int d = 0; d < n; ++d) {
    eurocode::Verdict v = eurocode::check_lateral_frequency(f[static_cast<std::size_t>(d)].front(), c.checks.limits);
    v.id = deck_id(d, v.id);
    if (viaduct) v.note += "; deck " + std::to_string(d + 1) + " alone";
    out.push_back(std::move(v));
    lat["decks"].push_back({{"deck", d + 1}, {"first_lateral_frequency_hz", f[static_cast<std::size_t>(d)].front()}});
  }

  if (c.checks.lateral_actions.empty()) {
    eurocode::Verdict v;
    v.id = "transverse_deflection";
    v.quantity = "change of angle and radius of curvature of the deck in plan";
    v.unit = "rad, m";
    v.clause = "EN 1990 A2.4.4.2.4(2), Table A2.8";
    v.status = eurocode::CheckStatus::not_checked;
    v.has_value = false;
    v.note =
        "no lateral action: give checks.lateral_actions (the nosing force of EN 1991-2 6.5.2, wind, centrifugal forces, "
        "each with its value and source) to check it";
    out.push_back(std::move(v));
  } else {
    std::string names;
    for (const LateralAction& a : c.checks.lateral_actions) names += (names.empty() ? "" : " + ") + a.name;
    const std::string how = "static, under " + names +
                            " together, the same way across the track, each point force at its most unfavourable node" + row;
    const LateralEnvelope env = lateral_static_envelope(lateral, c.checks.lateral_actions);
    for (const LateralAction& a : c.checks.lateral_actions) {  // what the values rest on, beside them
      json e = {{"name", a.name}, {"source", a.source}};
      if (a.force_N > 0) e["force_N"] = a.force_N;
      else e["line_load_N_per_m"] = a.line_load_N_per_m;
      lat["actions"].push_back(e);
    }
    auto governing = [&](double x) { return eurocode::GoverningCase{"lateral actions: " + names, 0.0, x}; };
    for (int d = 0; d < n; ++d) {
      const LateralDeckEnvelope& e = env.decks[static_cast<std::size_t>(d)];
      // The viaduct's two ends meet an embankment; a deck end at a joint is the joint's angle below.
      for (int side = 0; side < 2; ++side) {
        const bool first = side == 0;
        if ((first && d != 0) || (!first && d != n - 1)) continue;
        if (!viaduct && !first) continue;  // one deck: the larger of its two ends, once
        const double angle =
            viaduct ? (first ? e.rotation_begin_rad : e.rotation_end_rad) : std::max(e.rotation_begin_rad, e.rotation_end_rad);
        const double x =
            viaduct ? (first ? e.x_begin_m : e.x_end_m) : (e.rotation_begin_rad >= e.rotation_end_rad ? e.x_begin_m : e.x_end_m);
        eurocode::Verdict v = eurocode::check_transverse_angle(angle, eurocode::DeckEnd::abutment, governing(x), c.checks.limits);
        v.id = deck_id(d, v.id);
        v.note += "; " + how;
        out.push_back(std::move(v));
      }
      eurocode::Verdict r =
          eurocode::check_transverse_radius(1.0 / e.max_curvature_per_m, viaduct, governing(e.x_curvature_m), c.checks.limits);
      r.id = deck_id(d, r.id);
      r.note += "; largest lateral deflection " + format_number(e.max_deflection_m) +
                " m at x = " + format_number(e.x_deflection_m) + " m; " + how;
      out.push_back(std::move(r));
      json& dj = lat["decks"][static_cast<std::size_t>(d)];
      dj["max_deflection_m"] = e.max_deflection_m;
      dj["x_max_deflection_m"] = e.x_deflection_m;
      dj["min_radius_m"] = 1.0 / e.max_curvature_per_m;
      dj["x_min_radius_m"] = e.x_curvature_m;
      dj["angle_begin_rad"] = e.rotation_begin_rad;
      dj["angle_end_rad"] = e.rotation_end_rad;
    }
    for (const LateralJointEnvelope& jt : env.joints) {
      eurocode::Verdict v =
          eurocode::check_transverse_angle(jt.rotation_rad, eurocode::DeckEnd::between_decks, governing(jt.x_m), c.checks.limits);
      v.id = "bridge/joint" + std::to_string(jt.left_deck + 1) + "-" + std::to_string(jt.left_deck + 2) + "/" + v.id;
      v.note += "; " + how;
      out.push_back(std::move(v));
    }
  }
  j["lateral"] = lat;
  replace_planar_lateral_entries(verdicts, out);
}

}  // namespace viaduct::campaigns
