// The campaign's mass and stiffness bounds (/bounds: EN 1991-2 6.4.6.3.2 and the variants it names).
#include "campaigns/file/campaign_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "engine/coupled_passage.hpp"
#include "model_file/model_json.hpp"
#include "engine/structure.hpp"
#include "engine/vehicle.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"
#include "input/json_input.hpp"
#include "psd/errors.hpp"
#include "psd/irregularity_input.hpp"

namespace viaduct::campaigns::detail {

using json = nlohmann::json;
// "bounds": "en1991-2" (short for {"preset": "en1991-2"}), {"preset": "en1991-2"[, "ballast_kg_per_m"]}
// and/or {"variants": [{name, mass_factor, ballast_mass_factor, EI_factor, source}]}. The normalised form
// lists every variant with every factor (preset expanded).
std::vector<BridgeVariant> parse_bounds(const json& given, const std::string& ptr, const std::optional<TrackInput>& track,
                                        const BridgeInput& bridge, json& norm) {
  std::vector<BridgeVariant> out = {BridgeVariant{}};
  const json j = given.is_string() ? json{{"preset", given}} : given;
  const JsonObject o(j, ptr);
  const bool has_track = track.has_value();
  // The ballast bound needs ballast on the deck: with direct fastening it would change only the approach.
  const bool ballast_on_deck = track && track->ballast_on_bridge;
  if (!o.has("preset") && !o.has("variants"))
    throw InputError(ptr, "found " + describe_json(given) +
                              ", expected \"en1991-2\", {\"preset\": \"en1991-2\"} and/or {\"variants\": [...]}");
  if (o.has("preset")) {
    const std::string preset = o.string("preset");
    if (preset != "en1991-2") throw InputError(o.pointer("preset"), "found \"" + preset + "\", expected \"en1991-2\"");
    BridgeVariant up;
    up.name = "upper_mass";
    if (!has_track && o.has("ballast_kg_per_m")) {
      // A bare deck whose mass_kg_per_m holds its ballast: the ballast's share, given, + 30 % as a factor on
      // the deck's mass (one factor: one mass for every span).
      const double ballast = o.number("ballast_kg_per_m", NumberRule::positive, "kg/m");
      const double m = bridge.mass_kg_per_m.front();
      for (double mi : bridge.mass_kg_per_m)
        if (mi != m)
          throw InputError(o.pointer("ballast_kg_per_m"),
                           "found spans of different mass, expected one mass_kg_per_m for the ballast bound (or "
                           "explicit \"variants\" with mass_factor)");
      if (!(ballast < m))
        throw InputError(o.pointer("ballast_kg_per_m"),
                         "found " + fmt(ballast) + " kg/m, expected less than the deck's " + fmt(m) + " kg/m that holds it");
      up.mass_factor = 1.0 + 0.3 * ballast / m;  // EN 1991-2 6.4.6.3.2: +30 % ballast depth [M]
      up.source = "EN 1991-2 6.4.6.3.2 upper mass: ballast depth + 30 % of " + fmt(ballast) +
                  " kg/m ballast in the deck's mass (unverified: [M] in the fact sheet; saturated density not included - "
                  "give it as a variant)";
    } else {
      if (o.has("ballast_kg_per_m"))
        throw InputError(o.pointer("ballast_kg_per_m"),
                         "found a ballast mass with a \"track\" model, expected it only on a bare deck (the track "
                         "model's own ballast is bounded)");
      if (!ballast_on_deck)
        throw InputError(o.pointer("preset"),
                         has_track ? "found the en1991-2 ballast bound on a track without ballast on the deck "
                                     "(ballast_on_bridge false), expected explicit \"variants\" with mass_factor"
                                   : "found the en1991-2 ballast bound on a bare deck, expected \"ballast_kg_per_m\" (the "
                                     "ballast in the deck's mass, bounded + 30 %), a ballasted \"track\" or explicit "
                                     "\"variants\" with mass_factor");
      up.ballast_mass_factor = 1.3;  // EN 1991-2 6.4.6.3.2: +30 % ballast depth [M] (fact sheet: no source found)
      up.source =
          "EN 1991-2 6.4.6.3.2 upper mass: ballast depth + 30 % (unverified: [M] in the fact sheet; saturated "
          "density not included - give it as a variant)";
    }
    out.push_back(up);
  }
  if (o.has("variants")) {
    const json& arr = o.at("variants");
    if (!arr.is_array() || arr.empty())
      throw InputError(o.pointer("variants"), "found " + describe_json(arr) + ", expected a non-empty array of bridge variants");
    for (std::size_t k = 0; k < arr.size(); ++k) {
      const JsonObject v(arr[k], json_pointer_append(o.pointer("variants"), k));
      BridgeVariant bv;
      bv.name = v.string("name");
      if (bv.name.empty() || bv.name == "nominal" || bv.name.find_first_of("/@ ") != std::string::npos)
        throw InputError(v.pointer("name"),
                         "found \"" + bv.name + "\", expected a name other than \"nominal\" without '/', '@' or spaces");
      for (auto [key, field] : {std::pair<const char*, double*>{"mass_factor", &bv.mass_factor},
                                {"ballast_mass_factor", &bv.ballast_mass_factor},
                                {"EI_factor", &bv.EI_factor}}) {
        *field = v.number_or(key, 1.0, NumberRule::positive, "factor");
        if (*field < 0.1 || *field > 10.0)
          throw InputError(v.pointer(key), "found " + fmt(*field) + ", expected a factor in [0.1, 10]");
      }
      if (bv.ballast_mass_factor != 1.0 && !ballast_on_deck)
        throw InputError(v.pointer("ballast_mass_factor"),
                         std::string("found a ballast factor ") +
                             (has_track ? "with no ballast on the deck (ballast_on_bridge false)" : "without a track model") +
                             ", expected mass_factor (the deck's mass holds what it carries)");
      bv.source = v.string_or("source", "");
      v.reject_unknown_keys({"name", "mass_factor", "ballast_mass_factor", "EI_factor", "source"});
      out.push_back(bv);
    }
  }
  o.reject_unknown_keys({"preset", "ballast_kg_per_m", "variants"});
  const std::size_t first_user = out.size() - (o.has("variants") ? o.at("variants").size() : 0);
  for (std::size_t a = 1; a < out.size(); ++a)
    for (std::size_t b = a + 1; b < out.size(); ++b)
      if (out[a].name == out[b].name)
        throw InputError(json_pointer_append(json_pointer_append(o.pointer("variants"), b - first_user), "name"),
                         "found the variant \"" + out[a].name + "\" twice, expected unique names");
  if (out.size() > 9)
    throw InputError(o.pointer("variants"), "found " + std::to_string(out.size() - 1) + " variants, expected at most 8");
  norm = {{"variants", json::array()}};
  for (std::size_t k = 1; k < out.size(); ++k)
    norm["variants"].push_back({{"name", out[k].name},
                                {"mass_factor", out[k].mass_factor},
                                {"ballast_mass_factor", out[k].ballast_mass_factor},
                                {"EI_factor", out[k].EI_factor},
                                {"source", out[k].source}});
  return out;
}

}  // namespace viaduct::campaigns::detail
