#include "model_file/model_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/coupled_passage.hpp"
#include "input/json_input.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"

namespace viaduct {
namespace {

SupportStiffness parse_support_stiffness(const JsonObject& o, const std::string& key, SupportStiffness fallback,
                                         const std::string& unit) {
  if (!o.has(key)) return fallback;
  const auto& j = o.at(key);
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "rigid") return SupportStiffness::rigid();
    if (s == "free") return SupportStiffness::free();
  } else if (j.is_number()) {
    return SupportStiffness::elastic(checked_number(j, o.pointer(key), NumberRule::positive, unit));
  }
  throw InputError(o.pointer(key),
                   "found " + describe_json(j) + ", expected \"rigid\", \"free\" or a stiffness > 0 (" + unit + ")");
}

std::vector<double> per_span(const JsonObject& o, const std::string& key, std::size_t n_spans, const std::string& unit) {
  std::vector<double> v = o.numbers(key, NumberRule::positive, unit);
  if (v.size() == 1) v.assign(n_spans, v[0]);
  if (v.size() != n_spans)
    throw InputError(o.pointer(key), "found " + std::to_string(v.size()) + " values, expected one value or one per span (" +
                                         std::to_string(n_spans) + ")");
  return v;
}

// A deck's spans_m, EI_Nm2 and mass_kg_per_m (one value or one per span). A span below 2 m is a culvert, not
// a bridge span (0.5 m gave n0 = 8 kHz and a 72 kHz cut-off).
void read_segments(const JsonObject& o, BridgeInput& b);

void read_spans(const JsonObject& o, BridgeInput& b) {
  b.spans_m = o.numbers("spans_m", NumberRule::positive, "m");
  if (o.has("segments")) {
    read_segments(o, b);
  } else {
    b.EI_Nm2 = per_span(o, "EI_Nm2", b.spans_m.size(), "N·m²");
    b.mass_kg_per_m = per_span(o, "mass_kg_per_m", b.spans_m.size(), "kg/m");
  }
  // The deck's lateral bending stiffness (issue 40), beside segments too (one value per span).
  if (o.has("EI_lateral_Nm2")) b.EI_lateral_Nm2 = per_span(o, "EI_lateral_Nm2", b.spans_m.size(), "N·m²");
  for (std::size_t i = 0; i < b.spans_m.size(); ++i)
    if (b.spans_m[i] < min_span_m)
      throw InputError(json_pointer_append(o.pointer("spans_m"), i), "found " + format_number(b.spans_m[i]) +
                                                                         " m, expected a span of at least " +
                                                                         format_number(min_span_m) + " m (spans are in m)");
}

// A variable cross-section along the spans (issue 39): "segments", one list per span of {length_m, EI_Nm2,
// mass_kg_per_m} from the span's left end, in place of EI_Nm2 and mass_kg_per_m; the lengths of a span's
// segments add up to the span. A span of one segment is a uniform span (read as EI_Nm2 and mass_kg_per_m,
// so that it meshes bit for bit as before); the span's EI_Nm2 and mass_kg_per_m are the length-weighted means.
void read_segments(const JsonObject& o, BridgeInput& b) {
  for (const char* key : {"EI_Nm2", "mass_kg_per_m"})
    if (o.has(key))
      throw InputError(o.pointer(key), std::string("found beside \"segments\", expected ") + key +
                                           " in each segment ({\"length_m\", \"EI_Nm2\", \"mass_kg_per_m\"})");
  const std::string sp = o.pointer("segments");
  const auto& arr = o.at("segments");
  const std::size_t n = b.spans_m.size();
  if (!arr.is_array() || arr.size() != n)
    throw InputError(sp, "found " + describe_json(arr) + ", expected an array of " + std::to_string(n) +
                             " lists of segments, one per span of spans_m");
  b.segments.assign(n, {});
  b.EI_Nm2.assign(n, 0.0);
  b.mass_kg_per_m.assign(n, 0.0);
  bool any = false;
  for (std::size_t s = 0; s < n; ++s) {
    const std::string ps = json_pointer_append(sp, s);
    if (!arr[s].is_array() || arr[s].empty() || arr[s].size() > max_segments_per_span)
      throw InputError(ps, "found " + describe_json(arr[s]) + ", expected a list of 1 to " +
                               std::to_string(max_segments_per_span) +
                               " segments {\"length_m\", \"EI_Nm2\", \"mass_kg_per_m\"} along span " + std::to_string(s + 1));
    double total = 0.0, ei = 0.0, mass = 0.0;
    for (std::size_t k = 0; k < arr[s].size(); ++k) {
      const JsonObject g(arr[s][k], json_pointer_append(ps, k));
      SpanSegment seg;
      seg.length_m = g.number("length_m", NumberRule::positive, "m");
      seg.EI_Nm2 = g.number("EI_Nm2", NumberRule::positive, "N·m²");
      seg.mass_kg_per_m = g.number("mass_kg_per_m", NumberRule::positive, "kg/m");
      g.reject_unknown_keys({"length_m", "EI_Nm2", "mass_kg_per_m"});
      total += seg.length_m;
      ei += seg.length_m * seg.EI_Nm2;
      mass += seg.length_m * seg.mass_kg_per_m;
      b.segments[s].push_back(seg);
    }
    const double L = b.spans_m[s];
    if (!(std::abs(total - L) <= 1e-6 * L))
      throw InputError(ps, "found segments of " + format_number(total) + " m in all, expected the span's " + format_number(L) +
                               " m (spans_m/" + std::to_string(s) + "): the lengths of a span's segments add up to the span");
    if (b.segments[s].size() == 1) {  // one segment: the uniform span
      b.EI_Nm2[s] = b.segments[s][0].EI_Nm2;
      b.mass_kg_per_m[s] = b.segments[s][0].mass_kg_per_m;
      b.segments[s].clear();
    } else {
      b.EI_Nm2[s] = ei / total;
      b.mass_kg_per_m[s] = mass / total;
      any = true;
    }
  }
  if (!any) b.segments.clear();
}

// A deck's torsion (issue 40): GJ_Nm2 and torsional_inertia_kgm2_per_m (one value or one per span), both
// or neither (a twist DOF needs its stiffness and its inertia).
void read_torsion(const JsonObject& o, BridgeInput& b) {
  const bool gj = o.has("GJ_Nm2"), ip = o.has("torsional_inertia_kgm2_per_m");
  if (gj != ip)
    throw InputError(o.pointer(gj ? "torsional_inertia_kgm2_per_m" : "GJ_Nm2"),
                     std::string("missing beside \"") + (gj ? "GJ_Nm2" : "torsional_inertia_kgm2_per_m") +
                         "\", expected both GJ_Nm2 (N·m²) and torsional_inertia_kgm2_per_m (kg·m²/m, the deck's mass polar "
                         "moment per metre) for a deck with torsion, or neither");
  if (!gj) return;
  b.GJ_Nm2 = per_span(o, "GJ_Nm2", b.spans_m.size(), "N·m²");
  b.torsional_inertia_kgm2_per_m = per_span(o, "torsional_inertia_kgm2_per_m", b.spans_m.size(), "kg·m²/m");
}

// The tracks over the deck (issue 40): "tracks": [{"eccentricity_m": e}, …] from the deck's axis and the
// one "loaded_track" (0-based, default 0) the model carries, EN 1991-2 6.4.6 loading one track at a time.
// Two tracks closer than min_track_spacing_m stand on one another. Tracks need the deck's torsion.
void read_tracks(const JsonObject& o, BridgeInput& b) {
  if (o.has("loaded_track") && !o.has("tracks"))
    throw InputError(o.pointer("tracks"), "missing beside \"loaded_track\", expected the tracks it names");
  if (!o.has("tracks")) return;
  const std::string tp = o.pointer("tracks");
  if (!b.has_torsion())
    throw InputError(tp,
                     "found tracks on a deck without torsion, expected GJ_Nm2 and torsional_inertia_kgm2_per_m "
                     "beside them (a planar deck cannot carry a track off its axis)");
  const auto& arr = o.at("tracks");
  if (!arr.is_array() || arr.empty() || arr.size() > max_tracks)
    throw InputError(tp, "found " + describe_json(arr) + ", expected 1 to " + std::to_string(max_tracks) +
                             " tracks [{\"eccentricity_m\": e}, …]");
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const JsonObject t(arr[k], json_pointer_append(tp, k));
    const double e = t.number("eccentricity_m", NumberRule::any, "m");
    if (!(std::abs(e) <= max_track_eccentricity_m))
      throw InputError(t.pointer("eccentricity_m"), "found " + format_number(e) +
                                                        " m, expected |e| <= " + format_number(max_track_eccentricity_m) +
                                                        " m from the deck's axis (beyond any railway deck's width)");
    for (std::size_t q = 0; q < k; ++q)
      if (std::abs(e - b.track_eccentricity_m[q]) < min_track_spacing_m)
        throw InputError(t.pointer("eccentricity_m"),
                         "found " + format_number(e) + " m, " + format_number(std::abs(e - b.track_eccentricity_m[q])) +
                             " m from track " + std::to_string(q) + " (" + format_number(b.track_eccentricity_m[q]) +
                             " m): expected the tracks at least " + format_number(min_track_spacing_m) +
                             " m apart (the Berne gauge's vehicle width: closer, two trains stand on one another)");
    t.reject_unknown_keys({"eccentricity_m"});
    b.track_eccentricity_m.push_back(e);
  }
  if (o.has("loaded_track")) {
    const auto& l = o.at("loaded_track");
    if (!l.is_number_integer() || l.get<long long>() < 0 || l.get<long long>() >= static_cast<long long>(arr.size()))
      throw InputError(o.pointer("loaded_track"), "found " + describe_json(l) + ", expected a track of /bridge/tracks, 0 to " +
                                                      std::to_string(arr.size() - 1));
    b.loaded_track = l.get<int>();
  }
}

// A viaduct's "decks" (issue 39): each {spans_m, EI_Nm2, mass_kg_per_m, supports, continuity}, x from its
// own start, "joint_gap_m" between two decks; flattened into what the engine reads (spans in order,
// deck_spans, supports on the line's x). Keys shared by every deck stay at the bridge's top. Each deck's
// magnitudes and supports are checked as a bridge of its own, at its pointer.
struct DeckSupportAt {
  std::string pointer;  // its x_m
  int deck = 0;
  double x_local_m = 0.0;
};

// The keys of a deck and of the bridge, with the torsion ones where the caller reads them (issue 40):
// elsewhere they are refused before, and the unknown-key message does not offer them.
std::vector<std::string> keys_with(std::vector<std::string> keys, bool allow_torsion, std::vector<std::string> torsion) {
  if (allow_torsion) keys.insert(keys.end(), torsion.begin(), torsion.end());
  return keys;
}

// A damping ratio (fraction of critical) at o's "damping_ratio".
double read_damping_ratio(const JsonObject& o) {
  const double z = o.number("damping_ratio", NumberRule::non_negative, "fraction of critical");
  if (z >= max_damping_ratio)
    throw InputError(o.pointer("damping_ratio"), "found " + format_number(z) + ", expected a fraction of critical below " +
                                                     format_number(max_damping_ratio) + " (0.005 means 0.5 %)");
  return z;
}

// deck_zeta: each deck's own damping ratio where it gives one (issue 39).
void parse_decks(const JsonObject& o, BridgeInput& b, std::vector<DeckSupportAt>& support_at, bool allow_torsion,
                 std::vector<std::optional<double>>& deck_zeta) {
  const std::string dp = o.pointer("decks");
  const auto& arr = o.at("decks");
  if (!arr.is_array() || arr.empty())
    throw InputError(dp, "found " + describe_json(arr) + ", expected a non-empty array of decks");
  if (arr.size() > max_decks)
    throw InputError(dp, "found " + std::to_string(arr.size()) + " decks, expected at most " + std::to_string(max_decks));
  for (const char* key : {"spans_m", "EI_Nm2", "mass_kg_per_m", "segments", "supports", "continuity", "EI_lateral_Nm2"})
    if (o.has(key))
      throw InputError(o.pointer(key),
                       std::string("found beside \"decks\", expected it in each deck (\"decks\": [{\"") + key + "\": …}, …])");
  if (arr.size() > 1) {
    b.joint_gap_m = o.number("joint_gap_m", NumberRule::any, "m");
    if (!(b.joint_gap_m >= min_joint_gap_m))
      throw InputError(o.pointer("joint_gap_m"), "found " + format_number(b.joint_gap_m) +
                                                     " m, expected a joint gap of at least " + format_number(min_joint_gap_m) +
                                                     " m between two decks (a negative gap would make the decks overlap; deck "
                                                     "ends in contact are one continuous deck, not a joint)");
    if (b.joint_gap_m > max_joint_gap_m)
      throw InputError(o.pointer("joint_gap_m"),
                       "found " + format_number(b.joint_gap_m) + " m, expected at most " + format_number(max_joint_gap_m) +
                           " m: a track bridges an expansion joint of centimetres (under a track the gap must also be "
                           "shorter than the sleeper spacing)");
  } else if (o.has("joint_gap_m")) {
    (void)o.number("joint_gap_m", NumberRule::non_negative, "m");  // one deck: no joint
  }
  double x0 = 0.0;
  deck_zeta.assign(arr.size(), std::nullopt);
  for (std::size_t d = 0; d < arr.size(); ++d) {
    const JsonObject k(arr[d], json_pointer_append(dp, d));
    BridgeInput deck;
    read_spans(k, deck);
    const std::size_t n = deck.spans_m.size();
    if (n > 1 && !(k.has("continuity") && k.string("continuity") == "continuous"))
      throw InputError(k.pointer("continuity"),
                       (k.has("continuity") ? "found \"" + k.string("continuity") + "\"" : std::string("missing")) +
                           ", expected \"continuous\" for a deck of " + std::to_string(n) +
                           " spans (simply supported spans with joints between them are decks of their own)");
    if (n == 1 && k.has("continuity") && k.string("continuity") != "continuous" && k.string("continuity") != "simply_supported")
      throw InputError(k.pointer("continuity"),
                       "found \"" + k.string("continuity") + "\", expected \"simply_supported\" or \"continuous\" (one span)");
    const double Ld = deck.length_m();
    if (k.has("supports")) {
      const auto& sarr = k.at("supports");
      const std::string sp = k.pointer("supports");
      if (!sarr.is_array() || sarr.empty())
        throw InputError(sp, "found " + describe_json(sarr) +
                                 ", expected a non-empty array of supports (a deck without supports falls; omit the key for "
                                 "rigid bearings at its span ends)");
      for (std::size_t q = 0; q < sarr.size(); ++q) {
        const JsonObject so(sarr[q], json_pointer_append(sp, q));
        BridgeSupport sup;
        sup.x_m = so.number("x_m", NumberRule::any, "m");
        if (sup.x_m < -1e-9 * Ld || sup.x_m > Ld * (1 + 1e-9))
          throw InputError(so.pointer("x_m"), "found " + format_number(sup.x_m) + ", expected a point of deck " +
                                                  std::to_string(d + 1) + " in [0, " + format_number(Ld) +
                                                  "] m (x from the deck's own start)");
        sup.vertical = parse_support_stiffness(so, "vertical", SupportStiffness::rigid(), "N/m");
        sup.rotational = parse_support_stiffness(so, "rotational", SupportStiffness::free(), "N·m/rad");
        so.reject_unknown_keys({"x_m", "vertical", "rotational"});
        deck.supports.push_back(sup);
        support_at.push_back({so.pointer("x_m"), static_cast<int>(d), sup.x_m});
      }
      double x_end = 0.0;
      for (std::size_t i = 0; i + 1 < n; ++i) {
        x_end += deck.spans_m[i];
        const bool supported = std::any_of(deck.supports.begin(), deck.supports.end(), [&](const BridgeSupport& sup) {
          return std::abs(sup.x_m - x_end) <= 1e-6 * std::max(1.0, Ld);
        });
        if (!supported)
          throw InputError(sp, "found no support at x = " + format_number(x_end) + " m of deck " + std::to_string(d + 1) +
                                   ", where two of its spans meet: expected a support at every span end between two spans");
      }
    }
    for (const char* key : {"GJ_Nm2", "torsional_inertia_kgm2_per_m"})
      if (!allow_torsion && k.has(key))
        throw InputError(k.pointer(key),
                         "found a deck with torsion, expected a planar deck: this command does not check torsion "
                         "yet (issue 40); a campaign's bridge, `viaduct simulate` and `viaduct modes` take it");
    read_torsion(k, deck);
    if (d > 0 && deck.has_torsion() != b.has_torsion())  // every deck twists, or none (issue 40)
      throw InputError(k.pointer("GJ_Nm2"), std::string(deck.has_torsion() ? "found" : "missing") + " on deck " +
                                                std::to_string(d + 1) +
                                                ", expected GJ_Nm2 and "
                                                "torsional_inertia_kgm2_per_m on every deck of a viaduct or on none");
    if (d > 0 && deck.has_lateral() != b.has_lateral())  // every deck's lateral checks, or none (issue 40)
      throw InputError(k.pointer("EI_lateral_Nm2"), std::string(deck.has_lateral() ? "found" : "missing") + " on deck " +
                                                        std::to_string(d + 1) +
                                                        ", expected EI_lateral_Nm2 on every deck of a viaduct or on none");
    // A deck's own damping (issue 39): its ratio for its own Rayleigh fit, its Table 6.6 row and the damping's
    // source (those two the campaign reads); the bridge's beside "decks" for the decks that give none. The
    // Rayleigh modes are one pair for every deck (each deck's fit at its own modes i and j).
    if (k.has("rayleigh_modes"))
      throw InputError(k.pointer("rayleigh_modes"),
                       "found in a deck, expected \"rayleigh_modes\" once beside \"decks\": one pair of modes for every "
                       "deck of the viaduct (each deck's Rayleigh fit at its own modes i and j)");
    if (k.has("damping_ratio")) deck_zeta[d] = read_damping_ratio(k);
    for (const char* key : {"bridge_type", "damping_source"})
      if (k.has(key)) (void)k.string(key);
    k.reject_unknown_keys(keys_with({"spans_m", "EI_Nm2", "mass_kg_per_m", "segments", "supports", "continuity", "EI_lateral_Nm2",
                                     "damping_ratio", "bridge_type", "damping_source"},
                                    allow_torsion, {"GJ_Nm2", "torsional_inertia_kgm2_per_m"}));
    check_bridge_meaning(deck, json_pointer_append(dp, d));
    const std::vector<BridgeSupport> supports = supports_of(deck);  // the listed ones, or a bearing at every span end
    for (BridgeSupport sup : supports) {
      sup.x_m += x0;
      b.supports.push_back(sup);
    }
    b.spans_m.insert(b.spans_m.end(), deck.spans_m.begin(), deck.spans_m.end());
    b.EI_Nm2.insert(b.EI_Nm2.end(), deck.EI_Nm2.begin(), deck.EI_Nm2.end());
    b.mass_kg_per_m.insert(b.mass_kg_per_m.end(), deck.mass_kg_per_m.begin(), deck.mass_kg_per_m.end());
    if (!deck.segments.empty() && b.segments.empty()) b.segments.assign(b.spans_m.size() - n, {});
    if (!b.segments.empty()) {
      if (deck.segments.empty()) deck.segments.assign(n, {});
      b.segments.insert(b.segments.end(), deck.segments.begin(), deck.segments.end());
    }
    b.EI_lateral_Nm2.insert(b.EI_lateral_Nm2.end(), deck.EI_lateral_Nm2.begin(), deck.EI_lateral_Nm2.end());
    b.GJ_Nm2.insert(b.GJ_Nm2.end(), deck.GJ_Nm2.begin(), deck.GJ_Nm2.end());
    b.torsional_inertia_kgm2_per_m.insert(b.torsional_inertia_kgm2_per_m.end(), deck.torsional_inertia_kgm2_per_m.begin(),
                                          deck.torsional_inertia_kgm2_per_m.end());
    b.deck_spans.push_back(static_cast<int>(n));
    x0 += Ld + b.joint_gap_m;
  }
  if (arr.size() == 1) b.deck_spans.clear();  // one deck: the bridge of before
}

}  // namespace

// Long on purpose: every key of /bridge read where it is checked, in the order docs/model-format.md lists
// them, so that a key and its refusal stand together (JsonObject refuses what is not read).
BridgeInput parse_bridge(const nlohmann::json& j, const std::string& pointer, bool allow_decks, bool allow_torsion) {
  const JsonObject o(j, pointer);
  BridgeInput b;
  for (const char* key : {"GJ_Nm2", "torsional_inertia_kgm2_per_m", "tracks", "loaded_track"})
    if (!allow_torsion && o.has(key))
      throw InputError(o.pointer(key),
                       "found a deck with torsion and tracks, expected a planar deck: this command does not check "
                       "torsion yet (issue 40); a campaign's bridge, `viaduct simulate` and `viaduct modes` take it");
  std::vector<DeckSupportAt> deck_support_at;
  std::vector<std::optional<double>> deck_zeta;
  const bool decks = o.has("decks");
  if (decks && !allow_decks)
    throw InputError(o.pointer("decks"),
                     "found a viaduct of decks, expected one deck (\"spans_m\"): this command reads one deck (give "
                     "each deck as a bridge of its own here); `viaduct simulate` and campaigns run a viaduct "
                     "(docs/campaign.md, \"Viaducts\")");
  if (decks) {
    for (const char* key : {"GJ_Nm2", "torsional_inertia_kgm2_per_m"})
      if (o.has(key))
        throw InputError(o.pointer(key),
                         std::string("found beside \"decks\", expected it in each deck (\"decks\": [{\"") + key + "\": …}, …])");
    parse_decks(o, b, deck_support_at, allow_torsion, deck_zeta);
  } else {
    read_spans(o, b);
    read_torsion(o, b);
  }
  read_tracks(o, b);
  b.damping_ratio = o.has("damping_ratio") ? read_damping_ratio(o) : 0.0;
  // A viaduct of which some deck gives its own ratio (issue 39): every deck's, the bridge's where it gives none.
  if (std::any_of(deck_zeta.begin(), deck_zeta.end(), [](const std::optional<double>& z) { return z.has_value(); }))
    for (const std::optional<double>& z : deck_zeta) b.deck_damping_ratio.push_back(z.value_or(b.damping_ratio));
  if (b.deck_damping_ratio.size() == 1) {  // one deck: its ratio is the bridge's
    b.damping_ratio = b.deck_damping_ratio.front();
    b.deck_damping_ratio.clear();
  }
  if (o.has("rayleigh_modes")) {
    const auto& r = o.at("rayleigh_modes");
    if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer() || r[0].get<int>() < 1 ||
        r[1].get<int>() <= r[0].get<int>())
      throw InputError(o.pointer("rayleigh_modes"), "found " + describe_json(r) + ", expected [i, j] with 1 <= i < j");
    b.rayleigh_mode_i = r[0].get<int>();
    b.rayleigh_mode_j = r[1].get<int>();
  }
  b.element_m = o.number_or("element_m", 0.5, NumberRule::positive, "m");
  // A mesh beyond any bridge (a 2 km viaduct at 0.1 m) would exhaust memory in the modal analysis.
  if (b.length_m() / b.element_m > static_cast<double>(max_bridge_elements))
    throw InputError(o.pointer("element_m"),
                     "found " + format_number(b.element_m) + " m on a bridge of " + format_number(b.length_m()) + " m (" +
                         format_number(std::round(b.length_m() / b.element_m)) + " elements), expected at most " +
                         std::to_string(max_bridge_elements) + " bridge elements");
  try {
    (void)bridge_node_positions(b);
  } catch (const FieldError& e) {
    throw e.input_error(pointer);
  }
  const double L = b.length_m();
  if (decks) {
    // Each listed support at a node of its deck's mesh (x from the deck's start).
    for (const DeckSupportAt& at : deck_support_at) {
      bool at_node = false;
      for (double x : bridge_node_positions(deck_alone(b, at.deck)))
        at_node = at_node || std::abs(x - at.x_local_m) <= 1e-6 * std::max(1.0, L);
      if (!at_node)
        throw InputError(at.pointer, "found " + format_number(at.x_local_m) +
                                         ", expected a node of the deck's mesh (a multiple of element_m = " +
                                         format_number(b.element_m) + " from a span end)");
    }
    for (const char* key : {"bridge_type", "damping_source"})
      if (o.has(key)) (void)o.string(key);
    if (o.has("mass_includes_track")) {
      const auto& m = o.at("mass_includes_track");
      if (!m.is_boolean())
        throw InputError(o.pointer("mass_includes_track"), "found " + describe_json(m) + ", expected true or false");
      b.mass_includes_track = m.get<bool>();
    }
    o.reject_unknown_keys(keys_with({"decks", "joint_gap_m", "damping_ratio", "rayleigh_modes", "element_m",
                                     "mass_includes_track", "bridge_type", "damping_source"},
                                    allow_torsion, {"tracks", "loaded_track"}));
    return b;  // each deck's meaning checked in parse_decks
  }
  if (o.has("supports")) {
    const auto& arr = o.at("supports");
    const std::string sp = o.pointer("supports");
    if (!arr.is_array() || arr.empty())
      throw InputError(sp, "found " + describe_json(arr) + ", expected a non-empty array of supports");
    const std::vector<double> nodes = bridge_node_positions(b);
    for (std::size_t k = 0; k < arr.size(); ++k) {
      const JsonObject s(arr[k], json_pointer_append(sp, k));
      BridgeSupport sup;
      sup.x_m = s.number("x_m", NumberRule::any, "m");
      bool at_node = false;
      for (double x : nodes) at_node = at_node || std::abs(x - sup.x_m) <= 1e-6 * std::max(1.0, L);
      if (!at_node)
        throw InputError(s.pointer("x_m"), "found " + format_number(sup.x_m) + ", expected a node of the bridge mesh in [0, " +
                                               format_number(L) + "] (a multiple of element_m = " + format_number(b.element_m) +
                                               ")");
      sup.vertical = parse_support_stiffness(s, "vertical", SupportStiffness::rigid(), "N/m");
      sup.rotational = parse_support_stiffness(s, "rotational", SupportStiffness::free(), "N·m/rad");
      s.reject_unknown_keys({"x_m", "vertical", "rotational"});
      b.supports.push_back(sup);
    }
    // Listed supports replace the defaults: a span end between two spans without one would silently drop
    // a pier (spans [25, 25] supported at 0 and 50 m ran as one 50 m span, n0 = 1.48 Hz).
    double x_end = 0.0;
    for (std::size_t i = 0; i + 1 < b.spans_m.size(); ++i) {
      x_end += b.spans_m[i];
      const bool supported = std::any_of(b.supports.begin(), b.supports.end(), [&](const BridgeSupport& sup) {
        return std::abs(sup.x_m - x_end) <= 1e-6 * std::max(1.0, L);
      });
      if (!supported)
        throw InputError(sp, "found no support at x = " + format_number(x_end) + " m, where spans " + std::to_string(i) +
                                 " and " + std::to_string(i + 1) +
                                 " of /bridge/spans_m meet: expected a support at every span end "
                                 "between two spans (listed supports replace the defaults; one span without a pier is one span)");
    }
  }
  // A chain of spans is one continuous beam here; a viaduct of simply supported decks (a joint at every
  // pier) is "decks" (parse_decks): `init --spans 25,25` once analysed a continuous deck that passed at
  // 3.07 m/s² where each real 25 m deck fails at 5.69 (issue 38). The continuity must be stated.
  if (b.spans_m.size() > 1) {
    if (!o.has("continuity"))
      throw InputError(o.pointer("continuity"),
                       "missing, expected \"continuous\" for " + std::to_string(b.spans_m.size()) +
                           " spans: one continuous deck over its piers (a chain of simply supported decks with joints is "
                           "a viaduct: \"decks\": [{\"spans_m\": [L1]}, {\"spans_m\": [L2]}, …] with \"joint_gap_m\")");
    const std::string cont = o.string("continuity");
    if (cont != "continuous")
      throw InputError(o.pointer("continuity"),
                       "found \"" + cont +
                           "\", expected \"continuous\" (a chain of simply supported decks with joints is a viaduct: "
                           "\"decks\": [{\"spans_m\": [L1]}, {\"spans_m\": [L2]}, …] with \"joint_gap_m\")");
  } else if (o.has("continuity") && o.string("continuity") != "continuous" && o.string("continuity") != "simply_supported") {
    throw InputError(o.pointer("continuity"),
                     "found \"" + o.string("continuity") + "\", expected \"simply_supported\" or \"continuous\" (one span)");
  }
  if (o.has("mass_includes_track")) {
    const auto& m = o.at("mass_includes_track");
    if (!m.is_boolean())
      throw InputError(o.pointer("mass_includes_track"),
                       "found " + describe_json(m) +
                           ", expected true (mass_kg_per_m holds ballast and track) or false (the "
                           "structure alone)");
    b.mass_includes_track = m.get<bool>();
  }
  // The design data a campaign reads (its Table 6.6 row, a damping's source): strings the engine leaves alone.
  for (const char* key : {"bridge_type", "damping_source"})
    if (o.has(key)) (void)o.string(key);
  o.reject_unknown_keys(
      keys_with({"spans_m", "EI_Nm2", "mass_kg_per_m", "segments", "damping_ratio", "rayleigh_modes", "element_m", "supports",
                 "continuity", "mass_includes_track", "bridge_type", "damping_source", "EI_lateral_Nm2"},
                allow_torsion, {"GJ_Nm2", "torsional_inertia_kgm2_per_m", "tracks", "loaded_track"}));
  check_bridge_meaning(b, pointer);
  return b;
}

double track_mass_on_deck_kg_per_m(const std::optional<TrackInput>& t) {
  if (!t) return 0.0;
  return t->rail_mass_kg_per_m + (t->sleeper_mass_kg + (t->ballast_on_bridge ? t->ballast_mass_kg : 0.0)) / t->sleeper_spacing_m;
}

double settle_track_mass(BridgeInput& b, const std::optional<TrackInput>& track, const std::string& pointer, bool required) {
  const std::string ptr = json_pointer_append(pointer, "mass_includes_track");
  if (!track) {
    if (b.mass_includes_track == false)
      throw InputError(ptr,
                       "found false without a track model, expected true (or no key): a bare deck's mass_kg_per_m "
                       "must hold ballast and track, as no track model adds them (EN 1991-2 6.4.6.3.2)");
    return 0.0;
  }
  const double track_mass = track_mass_on_deck_kg_per_m(track);
  if (!b.mass_includes_track) {
    if (required)
      throw InputError(ptr, "missing, expected true (mass_kg_per_m holds ballast and track: the track model's " +
                                format_number(track_mass, 4) +
                                " kg/m on the deck is taken off it) or false (the structure alone: the track model adds its " +
                                format_number(track_mass, 4) + " kg/m), so that the track's mass is counted once");
    b.mass_includes_track = false;
  }
  if (!*b.mass_includes_track) return 0.0;
  for (std::size_t i = 0; i < b.mass_kg_per_m.size(); ++i) {
    const double structure = b.mass_kg_per_m[i] - track_mass;
    if (!(structure >= 0.25 * b.mass_kg_per_m[i]))
      throw InputError(json_pointer_append(pointer, "mass_kg_per_m"),
                       "found " + format_number(b.mass_kg_per_m[i]) +
                           " kg/m with ballast and track (mass_includes_track), of "
                           "which the track model carries " +
                           format_number(track_mass, 4) +
                           " kg/m: expected a deck whose structure is at least a quarter of its mass");
    b.mass_kg_per_m[i] = structure;
  }
  for (std::size_t s = 0; s < b.segments.size(); ++s)  // a span of segments: each segment's mass alike
    for (std::size_t k = 0; k < b.segments[s].size(); ++k) {
      double& m = b.segments[s][k].mass_kg_per_m;
      if (!(m - track_mass >= 0.25 * m))
        throw InputError(
            json_pointer_append(json_pointer_append(json_pointer_append(json_pointer_append(pointer, "segments"), s), k),
                                "mass_kg_per_m"),
            "found " + format_number(m) +
                " kg/m with ballast and track (mass_includes_track), of which the "
                "track model carries " +
                format_number(track_mass, 4) + " kg/m: expected a segment whose structure is at least a quarter of its mass");
      m -= track_mass;
    }
  // A deck with torsion (issue 40): the loaded track's layers stand at e, adding their m·e² to the polar
  // moment, which torsional_inertia_kgm2_per_m then holds once too much.
  const double e = b.loaded_eccentricity_m();
  for (std::size_t i = 0; i < b.torsional_inertia_kgm2_per_m.size(); ++i) {
    const double structure = b.torsional_inertia_kgm2_per_m[i] - track_mass * e * e;
    if (!(structure >= 0.25 * b.torsional_inertia_kgm2_per_m[i]))
      throw InputError(json_pointer_append(pointer, "torsional_inertia_kgm2_per_m"),
                       "found " + format_number(b.torsional_inertia_kgm2_per_m[i]) +
                           " kg·m²/m with ballast and track (mass_includes_track), of which the loaded track's layers at e = " +
                           format_number(e) + " m carry m·e² = " + format_number(track_mass * e * e, 4) +
                           " kg·m²/m: expected a deck whose structure holds at least a quarter of its polar moment");
    b.torsional_inertia_kgm2_per_m[i] = structure;
  }
  b.mass_includes_track = false;  // from here on: the structure alone
  return track_mass;
}

std::optional<TrackInput> parse_track(const nlohmann::json& j, const std::string& pointer) {
  if (j.is_null()) return std::nullopt;
  auto preset = [&](const std::string& name, const std::string& ptr) {
    try {
      return track_preset(name);
    } catch (const std::invalid_argument& e) {
      throw InputError(ptr, e.what());
    }
  };
  if (j.is_string()) return preset(j.get<std::string>(), pointer);
  if (!j.is_object())
    throw InputError(pointer, "found " + describe_json(j) + ", expected null (bare bridge), a preset name or an object");
  const JsonObject o(j, pointer);
  TrackInput t = preset(o.string_or("preset", "zhai2004"), o.pointer("preset"));
  if (o.has("rail")) {
    try {
      const RailSection r = rail_section(o.string("rail"));
      t.rail_EI_Nm2 = 2.0 * r.E_Pa * r.I_m4;  // both rails in the planar model
      t.rail_mass_kg_per_m = 2.0 * r.mass_kg_per_m;
    } catch (const std::invalid_argument& e) {
      throw InputError(o.pointer("rail"), e.what());
    }
  }
  std::vector<std::string> allowed = {"preset", "rail", "rail_element_m", "ballast_on_bridge"};
  o.read_numbers(
      {
          {"rail_EI_Nm2", &t.rail_EI_Nm2, NumberRule::positive, "N·m², both rails"},
          {"rail_mass_kg_per_m", &t.rail_mass_kg_per_m, NumberRule::positive, "kg/m, both rails"},
          {"sleeper_spacing_m", &t.sleeper_spacing_m, NumberRule::positive, "m"},
          {"sleeper_mass_kg", &t.sleeper_mass_kg, NumberRule::positive, "kg per sleeper"},
          {"pad_stiffness_N_per_m", &t.pad_stiffness_N_per_m, NumberRule::positive, "N/m per sleeper"},
          {"pad_damping_Ns_per_m", &t.pad_damping_Ns_per_m, NumberRule::non_negative, "N·s/m per sleeper"},
          {"ballast_mass_kg", &t.ballast_mass_kg, NumberRule::positive, "kg per sleeper"},
          {"ballast_stiffness_N_per_m", &t.ballast_stiffness_N_per_m, NumberRule::positive, "N/m per sleeper"},
          {"ballast_damping_Ns_per_m", &t.ballast_damping_Ns_per_m, NumberRule::non_negative, "N·s/m per sleeper"},
          {"subballast_stiffness_N_per_m", &t.subballast_stiffness_N_per_m, NumberRule::positive, "N/m per sleeper"},
          {"subballast_damping_Ns_per_m", &t.subballast_damping_Ns_per_m, NumberRule::non_negative, "N·s/m per sleeper"},
          {"under_sleeper_pad_stiffness_N_per_m", &t.under_sleeper_pad_stiffness_N_per_m, NumberRule::positive,
           "N/m per sleeper"},
          {"under_sleeper_pad_damping_Ns_per_m", &t.under_sleeper_pad_damping_Ns_per_m, NumberRule::non_negative,
           "N·s/m per sleeper"},
          {"approach_m", &t.approach_m, NumberRule::non_negative, "m"},
          {"end_transition_m", &t.end_transition_m, NumberRule::non_negative, "m (0 = none)"},
          {"end_stiffening", &t.end_stiffening, NumberRule::positive, "factor"},
          {"after_m", &t.after_m, NumberRule::non_negative, "m"},
      },
      allowed);
  if (o.has("rail") && (o.has("rail_EI_Nm2") || o.has("rail_mass_kg_per_m")))
    throw InputError(o.pointer("rail"), "found both a rail section and rail_EI_Nm2/rail_mass_kg_per_m, expected one of them");
  t.ballast_on_bridge = o.boolean_or("ballast_on_bridge", true);
  if (t.end_transition_m >= 0 && t.end_transition_m > std::min(t.approach_m, t.after_m))
    throw InputError(o.pointer(o.has("end_transition_m") ? "end_transition_m" : "approach_m"),
                     "found end_transition_m = " + format_number(t.end_transition_m) +
                         " m with approach_m = " + format_number(t.approach_m) + " m and after_m = " + format_number(t.after_m) +
                         " m, expected end_transition_m <= both");
  if (o.has("rail_element_m")) {
    const double h = o.number("rail_element_m", NumberRule::positive, "m");
    const double ratio = t.sleeper_spacing_m / h;
    const long n = std::lround(ratio);
    if (n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-6 * ratio)
      throw InputError(o.pointer("rail_element_m"), "found " + format_number(h) + ", expected the sleeper spacing (" +
                                                        format_number(t.sleeper_spacing_m) + " m) divided by a whole number");
    t.rail_elements_per_sleeper = static_cast<int>(n);
  }
  const double off_bridge_elements = (t.approach_m + t.after_m) / (t.sleeper_spacing_m / t.rail_elements_per_sleeper);
  if (off_bridge_elements > static_cast<double>(max_track_elements))
    throw InputError(pointer, "found approach_m + after_m = " + format_number(t.approach_m + t.after_m) +
                                  " m in rail elements of " + format_number(t.sleeper_spacing_m / t.rail_elements_per_sleeper) +
                                  " m (" + format_number(std::round(off_bridge_elements)) + " elements), expected at most " +
                                  std::to_string(max_track_elements) + " rail elements off the bridge");
  o.reject_unknown_keys(allowed);
  return t;
}

std::vector<Axle> parse_axles(const nlohmann::json& j, const std::string& pointer) {
  if (!j.is_array() || j.empty())
    throw InputError(pointer, "found " + describe_json(j) + ", expected a non-empty array of axles");
  if (j.size() > max_train_axles)  // engine/model_checks.hpp: a real train has at most about 200
    throw InputError(pointer, "found " + std::to_string(j.size()) + " axles, expected at most " +
                                  std::to_string(max_train_axles) + " (a real train has up to about 200)");
  std::vector<Axle> axles;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const JsonObject a(j[k], json_pointer_append(pointer, k));
    Axle ax;
    ax.offset_m = a.number("offset_m", NumberRule::non_negative, "m behind the leading axle");
    if (ax.offset_m > max_train_length_m)
      throw InputError(a.pointer("offset_m"), "found " + format_number(ax.offset_m) + " m, expected a train at most " +
                                                  format_number(max_train_length_m) + " m long");
    ax.load_N = a.number("load_N", NumberRule::positive, "N");
    if (ax.load_N < min_axle_load_N)  // 170 N for 170 kN passed a bridge at 0.001 m/s²
      throw InputError(a.pointer("load_N"), "found " + format_number(ax.load_N) + " N, expected an axle load of at least " +
                                                format_number(min_axle_load_N) + " N (loads are in N: 170 kN is 170000)");
    if (ax.load_N > 2e6)  // 200 t on one axle: beyond any railway vehicle (LM71 has 250 kN)
      throw InputError(a.pointer("load_N"), "found " + format_number(ax.load_N) + " N, expected an axle load of at most 2e6 N");
    a.reject_unknown_keys({"offset_m", "load_N"});
    axles.push_back(ax);
  }
  return axles;
}

// "scheme": "newmark" (β, γ as given) or a member of the generalised-α family with its high-frequency
// spectral radius ρ∞ (engine/newmark_recurrence.hpp, SolverSettings::family): "bossak" (Wood, Bossak &
// Zienkiewicz 1980), "hht" (Hilber, Hughes & Taylor 1977), "generalised_alpha" (Chung & Hulbert 1993):
// second order, dissipative near Nyquist.
void parse_scheme(const JsonObject& o, SolverSettings& s) {
  const std::string scheme = o.string_or("scheme", "newmark");
  const TimeScheme families[] = {TimeScheme::newmark, TimeScheme::bossak, TimeScheme::hht, TimeScheme::generalised_alpha};
  const TimeScheme* family =
      std::find_if(std::begin(families), std::end(families), [&](TimeScheme f) { return scheme == scheme_name(f); });
  if (family == std::end(families))
    throw InputError(o.pointer("scheme"),
                     "found \"" + scheme + "\", expected \"newmark\", \"bossak\", \"hht\" or \"generalised_alpha\"");
  if (*family == TimeScheme::newmark) {
    if (o.has("rho_infinity"))
      throw InputError(o.pointer("rho_infinity"),
                       "found it with the scheme \"newmark\", expected it only with \"scheme\": "
                       "\"bossak\", \"hht\" or \"generalised_alpha\"");
    return;
  }
  for (const char* k : {"newmark_beta", "newmark_gamma"})
    if (o.has(k))
      throw InputError(o.pointer(k),
                       "found it with the scheme \"" + scheme + "\", expected none: rho_infinity sets beta and gamma");
  const double rho = o.number_or("rho_infinity", default_rho_infinity, NumberRule::positive, "");
  if (rho < min_rho_infinity || rho > 1.0)
    throw InputError(o.pointer("rho_infinity"), "found " + format_number(rho) + ", expected " + format_number(min_rho_infinity) +
                                                    " to 1 (1: the trapezoidal rule, no numerical damping)");
  if (*family == TimeScheme::generalised_alpha && rho > max_generalised_alpha_rho_infinity)
    throw InputError(o.pointer("rho_infinity"),
                     "found " + format_number(rho) + ", expected " + format_number(min_rho_infinity) + " to " +
                         format_number(max_generalised_alpha_rho_infinity) +
                         " for \"generalised_alpha\" (towards 1 it becomes the midpoint rule, whose acceleration the "
                         "solver cannot recover; \"newmark\" or \"hht\" with rho_infinity 1 has no numerical damping)");
  set_scheme(s, *family, rho);
}

bool names_scheme(const nlohmann::json& j) {
  return j.is_object() && (j.contains("scheme") || j.contains("newmark_gamma") || j.contains("newmark_beta"));
}

void default_interaction_scheme(SolverSettings& s) { set_bossak(s, default_rho_infinity); }

void set_bossak(SolverSettings& s, double rho_infinity) { set_scheme(s, TimeScheme::bossak, rho_infinity); }

// γ = ½ − α_m + α_f, β = (1 − α_m + α_f)²/4 (Chung & Hulbert 1993, Eqs. 17 and 20): second order, and
// for the Bossak case (α_f = 0) γ = ½ − α_m, β = (1 − α_m)²/4 as Wood, Bossak & Zienkiewicz give it.
void set_scheme(SolverSettings& s, TimeScheme family, double rho_infinity) {
  s.family = family;
  s.rho_infinity = family == TimeScheme::newmark ? 1.0 : rho_infinity;
  if (family == TimeScheme::newmark) return;
  const double alpha_m = s.alpha_m(), alpha_f = s.alpha_f();
  s.newmark_gamma = 0.5 - alpha_m + alpha_f;
  s.newmark_beta = 0.25 * (1 - alpha_m + alpha_f) * (1 - alpha_m + alpha_f);
}

SolverSettings parse_solver(const nlohmann::json& j, const std::string& pointer) {
  const JsonObject o(j, pointer);
  SolverSettings s;
  // Absent or "auto" (issue 38): chosen from the model (engine/model_checks.hpp choose_step) by the caller.
  if (!o.has("dt_s")) s.dt_auto = true;
  else if (j.at("dt_s").is_string()) {
    if (o.string("dt_s") != "auto")
      throw InputError(o.pointer("dt_s"), "found " + describe_json(j.at("dt_s")) + ", expected a time step in s or \"auto\"");
    s.dt_auto = true;
  } else s.dt_s = o.number("dt_s", NumberRule::positive, "s");
  s.newmark_beta = o.number_or("newmark_beta", s.newmark_beta, NumberRule::positive, "");
  s.newmark_gamma = o.number_or("newmark_gamma", s.newmark_gamma, NumberRule::positive, "");
  parse_scheme(o, s);
  // Unconditional stability of Newmark needs 2β ≥ γ ≥ 1/2.
  if (s.newmark_gamma < 0.5)
    throw InputError(o.pointer("newmark_gamma"), "found " + format_number(s.newmark_gamma) + ", expected >= 0.5 (stability)");
  if (2.0 * s.newmark_beta < s.newmark_gamma - 1e-12)
    throw InputError(o.pointer("newmark_beta"), "found " + format_number(s.newmark_beta) + ", expected >= gamma/2 = " +
                                                    format_number(s.newmark_gamma / 2) + " (unconditional stability)");
  // The solver keeps (u, w₁, w₂) and recovers u̇, ü by a 2 × 2 system whose determinant is
  // (2γ − 1 − 2β)/(2β) (engine/newmark_recurrence.hpp): zero for β = γ − ½, possible only for γ ≥ 1.
  if (std::abs(s.newmark_beta - (s.newmark_gamma - 0.5)) < 1e-9)
    throw InputError(o.pointer("newmark_beta"), "found " + format_number(s.newmark_beta) +
                                                    " = gamma - 1/2, expected any other value "
                                                    "(the velocity is undetermined for it; gamma >= 1 is seldom wanted)");
  s.free_vibration_s = o.number_or("free_vibration_s", 0.0, NumberRule::non_negative, "s");
  // Bounds that keep the step count of any passage a sane integer (the engine casts it to int).
  if (s.dt_s < min_dt_s)
    throw InputError(o.pointer("dt_s"),
                     "found " + format_number(s.dt_s) + ", expected a time step >= " + format_number(min_dt_s) + " s");
  if (s.free_vibration_s > max_free_vibration_s)
    throw InputError(o.pointer("free_vibration_s"), "found " + format_number(s.free_vibration_s) + ", expected at most " +
                                                        format_number(max_free_vibration_s) + " s");
  s.force = o.boolean_or("force", false);
  o.reject_unknown_keys({"dt_s", "scheme", "rho_infinity", "newmark_beta", "newmark_gamma", "free_vibration_s", "force"});
  return s;
}

bool parse_start(const JsonObject& o, bool interaction, bool has_track) {
  const std::string start = o.string_or("start", "entering");
  if (start != "entering" && start != "on_track")
    throw InputError(o.pointer("start"), "found \"" + start + "\", expected \"entering\" or \"on_track\"");
  if (start == "on_track" && !interaction)
    throw InputError(o.pointer("start"), "found \"on_track\" without interaction, expected it only for multibody trains");
  if (start == "on_track" && !has_track)
    throw InputError(o.pointer("start"), "found \"on_track\" on a bare bridge, expected a \"track\" to stand the train on");
  return start == "on_track";
}

double interaction_element_m(const BridgeInput& bridge, const std::optional<TrackInput>& track) {
  return track ? track->sleeper_spacing_m / track->rail_elements_per_sleeper : bridge.element_m;
}

OutputRequest parse_outputs(const nlohmann::json& j, const std::string& pointer, const BridgeInput& bridge,
                            const std::optional<TrackInput>& track) {
  const JsonObject o(j, pointer);
  OutputRequest out;
  const double L = bridge.length_m();
  if (o.has("sections_m")) {
    out.sections_m = o.numbers("sections_m", NumberRule::any, "m");
    if (out.sections_m.size() > max_output_sections)
      throw InputError(o.pointer("sections_m"), "found " + std::to_string(out.sections_m.size()) +
                                                    " sections, expected at most " + std::to_string(max_output_sections));
    for (std::size_t k = 0; k < out.sections_m.size(); ++k)
      if (out.sections_m[k] < 0 || out.sections_m[k] > L)
        throw InputError(
            json_pointer_append(o.pointer("sections_m"), k),
            "found " + format_number(out.sections_m[k]) + ", expected a bridge section within [0, " + format_number(L) + "] m");
    if (bridge.deck_spans.size() > 1) {  // a viaduct: on a deck, not in a joint gap
      const std::vector<DeckExtent> decks = deck_extents(bridge);
      for (std::size_t k = 0; k < out.sections_m.size(); ++k) {
        const double x = out.sections_m[k], tol = 1e-9 * std::max(1.0, L);
        if (std::none_of(decks.begin(), decks.end(),
                         [&](const DeckExtent& d) { return x >= d.x_begin_m - tol && x <= d.x_end_m + tol; }))
          throw InputError(json_pointer_append(o.pointer("sections_m"), k),
                           "found " + format_number(x) + ", expected a section on a deck, not in a joint gap between two decks");
      }
    }
  } else if (bridge.deck_spans.size() > 1) {  // a viaduct: the mid-span of every span of every deck
    for (const DeckExtent& d : deck_extents(bridge)) {
      double x = d.x_begin_m;
      for (int k = 0; k < d.n_spans; ++k) {
        const double s = bridge.spans_m[static_cast<std::size_t>(d.first_span + k)];
        out.sections_m.push_back(x + s / 2), x += s;
      }
    }
  } else {
    double x = 0.0;
    for (double s : bridge.spans_m) out.sections_m.push_back(x + s / 2), x += s;
  }
  if (o.has("rail_sections_m")) {
    if (!track) throw InputError(o.pointer("rail_sections_m"), "found rail points, expected none: the model has no track");
    out.rail_sections_m = o.numbers("rail_sections_m", NumberRule::any, "m");
    if (out.rail_sections_m.size() > max_output_sections)
      throw InputError(o.pointer("rail_sections_m"), "found " + std::to_string(out.rail_sections_m.size()) +
                                                         " sections, expected at most " + std::to_string(max_output_sections));
    for (std::size_t k = 0; k < out.rail_sections_m.size(); ++k) {
      const double x = out.rail_sections_m[k];
      if (x < -track->approach_m || x > L + track->after_m)
        throw InputError(json_pointer_append(o.pointer("rail_sections_m"), k),
                         "found " + format_number(x) + ", expected a rail point within [" + format_number(-track->approach_m) +
                             ", " + format_number(L + track->after_m) + "] m");
    }
  }
  for (const char* key : {"vehicles", "wheels"}) {
    if (!o.has(key)) continue;
    const auto& arr = o.at(key);
    if (!arr.is_array()) throw InputError(o.pointer(key), "found " + describe_json(arr) + ", expected an array of indices");
    for (std::size_t k = 0; k < arr.size(); ++k) {
      if (!arr[k].is_number_integer() || arr[k].get<long long>() < 0)
        throw InputError(json_pointer_append(o.pointer(key), k),
                         "found " + describe_json(arr[k]) + ", expected an index >= 0 (running order, 0 = leading)");
      (std::string(key) == "vehicles" ? out.vehicle_histories : out.wheel_histories).push_back(arr[k].get<int>());
    }
  }
  out.history_every = o.integer_or("history_every", 1, 1);
  // Issue 39 item 3: the sections' dynamic shear and the supports' reactions, in summary.json and history.csv.
  out.shear = o.boolean_or("shear", false);
  out.reactions = o.boolean_or("reactions", false);
  out.force_histories = out.shear || out.reactions;
  o.reject_unknown_keys({"sections_m", "rail_sections_m", "vehicles", "wheels", "history_every", "shear", "reactions"});
  return out;
}

// A relative file name in the model (a train library, an irregularity CSV) against the model's folder.
std::string resolve_model_path(const std::string& base_dir, const std::string& path) {
  if (base_dir.empty() || path.empty() || path[0] == '/') return path;
  return base_dir + "/" + path;
}

namespace {
// A CSV profile's short wavelength for the automatic step (issue 38): 2π·rms(z′)/rms(z″) from central
// differences — exactly λ for a sine, the curvature-weighted wavelength of a random profile (its short end,
// where the contact force is made). Never below 10 samples (psd's sampling rule); 0 for a flat profile.
double curvature_wavelength_m(const IrregularityCsv& csv) {
  const std::vector<double>& z = csv.z_m;
  double s1 = 0.0, s2 = 0.0;
  for (std::size_t i = 1; i + 1 < z.size(); ++i) {
    const double d1 = (z[i + 1] - z[i - 1]) / (2 * csv.dx_m), d2 = (z[i + 1] - 2 * z[i] + z[i - 1]) / (csv.dx_m * csv.dx_m);
    s1 += d1 * d1;
    s2 += d2 * d2;
  }
  if (!(s2 > 0)) return 0.0;
  return std::max(10.0 * csv.dx_m, 2 * M_PI * std::sqrt(s1 / s2));
}
}  // namespace

PassageInput parse_model(const nlohmann::json& root, const std::string& base_dir) {
  const JsonObject o(root, "");
  PassageInput p;
  p.bridge = parse_bridge(o.at("bridge"), o.pointer("bridge"), true, true);
  p.track = o.has("track") ? parse_track(o.at("track"), o.pointer("track")) : std::nullopt;
  // A viaduct's joint under a track (issue 39): the model rests a sleeper over the gap on both deck ends.
  if (p.track && p.bridge.deck_spans.size() > 1 && !(p.bridge.joint_gap_m < p.track->sleeper_spacing_m))
    throw InputError("/bridge/joint_gap_m", "found " + format_number(p.bridge.joint_gap_m) +
                                                " m, expected less than the track's sleeper spacing (" +
                                                format_number(p.track->sleeper_spacing_m) +
                                                " m): the model rests a sleeper over a joint on both deck ends through its "
                                                "ballast, which holds while no more than one sleeper lies over the gap");
  (void)settle_track_mass(p.bridge, p.track, o.pointer("bridge"), false);
  if (o.has("train") == o.has("axles"))
    throw InputError(o.has("train") ? "/axles" : "/train", "expected exactly one of \"axles\" (moving forces) or \"train\"");
  if (o.has("axles")) {
    p.axles = parse_axles(o.at("axles"), o.pointer("axles"));
    if (o.has("interaction") && o.boolean_or("interaction", false))
      throw InputError(o.pointer("interaction"),
                       "found true, expected false: \"axles\" are moving forces; give a \"train\" for interaction");
  } else {
    p.train = parse_train(o.at("train"), o.pointer("train"), base_dir);
    p.interaction = o.boolean_or("interaction", true);
  }
  if (o.has("irregularity") && !o.is_null("irregularity")) {
    const JsonObject irr = o.object("irregularity");
    const std::string csv = irr.string("csv");
    if (csv.empty())
      throw InputError(irr.pointer("csv"),
                       "found \"\", expected the path of an irregularity CSV (or no \"irregularity\" for a smooth rail)");
    p.irregularity_csv = resolve_model_path(base_dir, csv);
    irr.reject_unknown_keys({"csv"});
  } else if (o.has("irregularity")) {
    (void)o.at("irregularity");
  }
  p.speed_m_per_s = o.number("speed_kmh", NumberRule::positive, "km/h") / 3.6;
  if (p.speed_m_per_s * 3.6 > max_speed_kmh)
    throw InputError(o.pointer("speed_kmh"), "found " + format_number(p.speed_m_per_s * 3.6) +
                                                 ", expected a train speed <= " + format_number(max_speed_kmh) + " km/h");
  p.solver = parse_solver(o.has("solver") ? o.at("solver") : nlohmann::json::object(), "/solver");
  if (p.interaction && !(o.has("solver") && names_scheme(root["solver"]))) default_interaction_scheme(p.solver);
  // No dt given (issue 38): 1/(120 f_cut) of the bare deck, and for interaction at most ν·h and, on a CSV
  // profile, 1/200 of its curvature wavelength per step.
  // An explicit step is held to the same wavelength rule (refused, as ν is, unless "force").
  if (p.interaction && !p.irregularity_csv.empty())
    p.irregularity = read_irregularity_csv(p.irregularity_csv, "/irregularity/csv");
  const double wavelength = p.irregularity.z_m.empty() ? 0.0 : curvature_wavelength_m(p.irregularity);
  if (p.solver.dt_auto)
    choose_step(p.solver, bare_deck_cutoff_hz(p.bridge), p.speed_m_per_s,
                p.interaction ? interaction_step_m(interaction_element_m(p.bridge, p.track), wavelength) : 0.0);
  if (p.interaction)
    check_interaction_scheme(p.solver, interaction_element_m(p.bridge, p.track), p.speed_m_per_s, "/solver", wavelength);
  p.start_on_track = parse_start(o, p.interaction, p.track.has_value());
  if (p.start_on_track) p.track->approach_m = on_track_approach_m(*p.track, TrainModel::build(*p.train).length_m());
  p.outputs = o.has("outputs") ? parse_outputs(o.at("outputs"), o.pointer("outputs"), p.bridge, p.track)
                               : parse_outputs(nlohmann::json::object(), "/outputs", p.bridge, p.track);
  for (auto [key, limit] : {std::pair<const char*, std::size_t>{"name", max_name_chars}, {"description", 100 * max_name_chars}})
    if (o.string_or(key, "").size() > limit)
      throw InputError(o.pointer(key), "found " + std::to_string(o.string_or(key, "").size()) + " characters, expected at most " +
                                           std::to_string(limit));
  // What the passage costs, from its inputs (issue 18): steps and recorded values bounded before the run.
  {
    double train_length = 0.0;
    if (p.train) {
      try {
        train_length = TrainModel::build(*p.train).length_m();
      } catch (const std::invalid_argument& e) {
        throw InputError("/train", std::string("found a train the vehicle model rejects: ") + e.what());
      }
    }
    for (const Axle& a : p.axles) train_length = std::max(train_length, a.offset_m);
    const double path = p.bridge.length_m() + (p.track ? p.track->approach_m + p.track->after_m : 0.0) + train_length;
    const double columns = 1.0 + 4.0 * static_cast<double>(p.outputs.sections_m.size() + p.outputs.rail_sections_m.size()) +
                           3.0 * static_cast<double>(p.outputs.vehicle_histories.size() + p.outputs.wheel_histories.size());
    check_passage_extent(path, p.speed_m_per_s, p.solver, columns / std::max(1, p.outputs.history_every), "/speed_kmh",
                         "/solver/dt_s");
  }
  o.reject_unknown_keys({"name", "description", "bridge", "track", "axles", "train", "interaction", "irregularity", "speed_kmh",
                         "solver", "outputs", "start"});
  return p;
}

}  // namespace viaduct
