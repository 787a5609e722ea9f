// A campaign's deck with torsion and several tracks (campaigns/file/tracks.hpp, issue 40).
#include "campaigns/file/tracks.hpp"

#include <cmath>

#include "campaigns/file/campaign_sections.hpp"
#include "model_file/model_json.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

int n_tracks(const Campaign& c) {
  return c.bridge.track_eccentricity_m.empty() ? 1 : static_cast<int>(c.bridge.track_eccentricity_m.size());
}

std::vector<double> track_eccentricities_m(const Campaign& c) {
  return c.bridge.track_eccentricity_m.empty() ? std::vector<double>{0.0} : c.bridge.track_eccentricity_m;
}

BridgeInput bending_deck(const BridgeInput& bridge) {
  if (!bridge.has_torsion()) return bridge;
  BridgeInput b = bridge;
  b.GJ_Nm2.clear();
  b.torsional_inertia_kgm2_per_m.clear();
  b.track_eccentricity_m.clear();
  b.loaded_track = 0;
  return b;
}

BridgeInput track_bridge(const Campaign& c, int v, int k) {
  BridgeInput b = variant_bridge(c, v);
  if (k == 0 || !b.has_torsion()) return b;
  b.loaded_track = k;
  // The structure's polar moment is the given one less the loaded track's m·e² where the given one held the
  // track (settle_track_mass took track 0's off): track k's instead.
  // An uncertain run's bridge (a variant that overrides) took its own track's m·e0² off: its m, not the nominal.
  if (c.mass_given_includes_track) {
    const BridgeVariant& bv = c.variants.at(static_cast<std::size_t>(v));
    const double m = bv.overrides ? track_mass_on_deck_kg_per_m(bv.track) : c.track_mass_on_deck_kg_per_m;
    const double e0 = b.track_eccentricity_m[0], ek = b.track_eccentricity_m[k];
    for (double& ip : b.torsional_inertia_kgm2_per_m) ip += m * (e0 * e0 - ek * ek);
  }
  return b;
}

BridgeInput modal_track_bridge(const Campaign& c, int v, int k) {
  if (!c.bridge.has_torsion()) return modal_bridge(variant_bridge(c, v), variant_track(c, v));
  BridgeInput b = track_bridge(c, v, k);
  const double m = track_mass_on_deck_kg_per_m(variant_track(c, v)), e = b.loaded_eccentricity_m();
  for (double& mu : b.mass_kg_per_m) mu += m;
  for (auto& span : b.segments)
    for (SpanSegment& s : span) s.mass_kg_per_m += m;
  for (double& ip : b.torsional_inertia_kgm2_per_m) ip += m * e * e;
  return b;
}

namespace detail {

// Standard gauge 1 435 mm, the rails' distance s in EN 1990 A2.4.4.2.2's twist over 3 m (Figure A2.1: s
// from memory, the fact sheet does not give it; the gauge itself is the TSI INF / EN 13848 nominal value):
// an input, gauge_m, where a line has another.
constexpr double standard_gauge_m = 1.435;
// Any railway's gauge: metre gauge to the Iberian 1 668 mm (a value outside is a typing error, mm for m).
constexpr double min_gauge_m = 0.6, max_gauge_m = 1.7;
constexpr double max_deck_width_m = 2 * max_track_eccentricity_m + 10.0;

json read_deck_tracks(const json& bridge, const std::string& pointer, Campaign& c) {
  if (!bridge.is_object()) return bridge;  // parse_bridge names what is wrong
  const JsonObject b(bridge, pointer);
  if (b.has("loaded_track"))
    throw InputError(b.pointer("loaded_track"),
                     "found a loaded track, expected none in a campaign: every case runs with each track of "
                     "/bridge/tracks loaded in turn (EN 1991-2 6.4.6: one track loaded at a time), as groups "
                     "\"<group>@track<k>\"");
  json out = bridge;
  if (b.has("deck_width_m")) {
    c.deck_width_m = b.number("deck_width_m", NumberRule::positive, "m");
    if (c.deck_width_m > max_deck_width_m)
      throw InputError(b.pointer("deck_width_m"),
                       "found " + fmt(c.deck_width_m) + " m, expected a deck width of at most " + fmt(max_deck_width_m) + " m");
    out.erase("deck_width_m");
  }
  if (b.has("gauge_m")) {
    c.gauge_m = b.number("gauge_m", NumberRule::positive, "m");
    if (c.gauge_m < min_gauge_m || c.gauge_m > max_gauge_m)
      throw InputError(b.pointer("gauge_m"), "found " + fmt(c.gauge_m) + " m, expected a track gauge in [" + fmt(min_gauge_m) +
                                                 ", " + fmt(max_gauge_m) + "] m (standard gauge 1.435 m, the default)");
    out.erase("gauge_m");
  } else {
    c.gauge_m = standard_gauge_m;
  }
  return out;
}

void check_deck_tracks(Campaign& c, const BridgeInput& given, json& bridge_norm) {
  const BridgeInput& b = c.bridge;
  if (!b.has_torsion()) {
    if (c.deck_width_m > 0)
      throw InputError("/bridge/deck_width_m",
                       "found a deck width on a deck without torsion, expected GJ_Nm2 and torsional_inertia_kgm2_per_m "
                       "beside it (a planar deck has no width: its tracks stand on its axis)");
    return;
  }
  if (!(c.deck_width_m > 0))
    throw InputError("/bridge/deck_width_m",
                     "missing, expected the deck's width (m) for a deck with torsion: its tracks must lie on it and its "
                     "edges' acceleration w + e·φ is read at e = ±width/2");
  const std::vector<double> e = track_eccentricities_m(c);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double reach = std::abs(e[k]) + c.gauge_m / 2;  // the outer rail
    if (reach > c.deck_width_m / 2 * (1 + 1e-12))
      throw InputError(b.track_eccentricity_m.empty() ? std::string("/bridge/deck_width_m")
                                                      : "/bridge/tracks/" + std::to_string(k) + "/eccentricity_m",
                       "found a track at e = " + fmt(e[k]) + " m whose outer rail (half the gauge " + fmt(c.gauge_m) +
                           " m further) is " + fmt(reach) + " m from the deck's axis, expected it on the deck of width " +
                           fmt(c.deck_width_m) + " m (within " + fmt(c.deck_width_m / 2) + " m of the axis)");
  }
  // Each loaded track's m·e² off the given polar moment (track_bridge): at least a quarter left, as
  // settle_track_mass asks for the loaded track of MODEL.json.
  if (c.mass_given_includes_track)
    for (std::size_t k = 1; k < e.size(); ++k)
      for (double ip : given.torsional_inertia_kgm2_per_m)
        if (!(ip - c.track_mass_on_deck_kg_per_m * e[k] * e[k] >= 0.25 * ip))
          throw InputError("/bridge/torsional_inertia_kgm2_per_m",
                           "found " + fmt(ip) + " kg·m²/m with ballast and track (mass_includes_track), of which track " +
                               std::to_string(k) + "'s layers at e = " + fmt(e[k]) +
                               " m carry m·e² = " + fmt(c.track_mass_on_deck_kg_per_m * e[k] * e[k]) +
                               " kg·m²/m: expected a deck whose structure holds at least a quarter of its polar moment");
  // The normalised bridge: as given (mass_includes_track kept), so that each track's polar moment re-parses alike.
  bridge_norm = bridge_json(given);
  bridge_norm["deck_width_m"] = c.deck_width_m;
  bridge_norm["gauge_m"] = c.gauge_m;
}

void expand_track_groups(const JsonObject& o, Campaign& c) {
  if (!c.bridge.has_torsion()) return;
  // Modal groups too (issue 40): the modal solver loads the deck on the loaded track's line and reads it there,
  // with the deck's torsional modes (eurocode/modal_solver.hpp, modal_track_bridge).
  const int n = n_tracks(c);
  if (n < 2) return;
  // An uncertain study's runs parse the campaign without "uncertain": each run's groups are expanded here
  // too, each loaded track in turn (add_uncertain_runs names them <group>@<run>@track<k>).
  (void)o;
  std::vector<TrainGroup> groups;
  for (const TrainGroup& g : c.groups) {
    if (g.base_name.find('@') != std::string::npos)
      throw InputError("/trains/" + std::to_string(g.source_index) + "/name",
                       "found \"" + g.base_name + "\", expected a name without '@' (it names the loaded track of a group)");
    for (int k = 0; k < n; ++k) {
      TrainGroup t = g;
      t.name = g.name + "@track" + std::to_string(k);
      t.loaded_track = k;
      groups.push_back(std::move(t));
    }
  }
  c.groups = std::move(groups);
}

}  // namespace detail
}  // namespace viaduct::campaigns
