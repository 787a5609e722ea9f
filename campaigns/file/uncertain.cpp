#include "campaigns/file/uncertain.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <set>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/parallel.hpp"
#include "campaigns/statistics/estimators.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"

namespace viaduct::campaigns {
namespace {

using json = nlohmann::json;

std::string fmt(double v) { return format_number(v); }

// Upper bounds that keep a study's run count and its intervals sane (hostile input, docs/reliability.md).
constexpr int max_samples = 100000;
// Each run is parsed as a campaign (about 15 ms, bench/RESULTS.md) and holds its own models: 20 000 runs
// take about 5 min to start and a few GB at most.
constexpr std::size_t max_runs = 20000;
constexpr int max_parameters = 32;

Distribution parse_law(const JsonObject& o, std::string& law, json& n) {
  law = o.string("distribution");
  Distribution d;
  const auto spread = [&](double mean) {  // "std" or "cov" (coefficient of variation), one of them
    if (o.has("std") == o.has("cov"))
      throw InputError(
          o.has("std") ? o.pointer("cov") : o.pointer("std"),
          "found " + std::string(o.has("std") ? "both std and cov" : "neither std nor cov") + ", expected one of them");
    const double sd =
        o.has("std") ? o.number("std", NumberRule::positive, "") : o.number("cov", NumberRule::positive, "") * std::abs(mean);
    if (!(sd > 0.0 && std::isfinite(sd)))
      throw InputError(o.pointer("cov"), "found a standard deviation of " + fmt(sd) + " (cov × |mean|), expected a positive one");
    return sd;
  };
  std::vector<std::string> allowed = {"pointer", "name", "distribution", "source", "lower", "upper"};
  if (law == "normal") {
    d.kind = Distribution::Kind::normal;
    d.a = o.number("mean", NumberRule::any, "");
    d.b = spread(d.a);
    n["mean"] = d.a;
    n["std"] = d.b;
    allowed.insert(allowed.end(), {"mean", "std", "cov"});
  } else if (law == "lognormal") {
    d.kind = Distribution::Kind::lognormal;
    if ((o.has("mu_ln") || o.has("sigma_ln")) && (o.has("mean") || o.has("std") || o.has("cov")))
      throw InputError(o.has("mean")  ? o.pointer("mean")
                       : o.has("std") ? o.pointer("std")
                                      : o.pointer("cov"),
                       "found both mu_ln/sigma_ln and mean/std/cov, expected one parameterisation of the lognormal law");
    if (o.has("mu_ln") || o.has("sigma_ln")) {
      d.a = o.number("mu_ln", NumberRule::any, "");
      d.b = o.number("sigma_ln", NumberRule::positive, "");
    } else {
      // From the mean and the spread of X: σ_ln² = ln(1 + cov²), μ_ln = ln(mean) − σ_ln²/2.
      const double mean = o.number("mean", NumberRule::positive, "");
      const double cov = spread(mean) / mean;
      d.b = std::sqrt(std::log1p(cov * cov));
      d.a = std::log(mean) - 0.5 * d.b * d.b;
    }
    n["mu_ln"] = d.a;
    n["sigma_ln"] = d.b;
    allowed.insert(allowed.end(), {"mean", "std", "cov", "mu_ln", "sigma_ln"});
  } else if (law == "uniform") {
    d.kind = Distribution::Kind::uniform;
    d.a = o.number("min", NumberRule::any, "");
    d.b = o.number("max", NumberRule::any, "");
    if (!(d.b > d.a)) throw InputError(o.pointer("max"), "found " + fmt(d.b) + ", expected more than min = " + fmt(d.a));
    n["min"] = d.a;
    n["max"] = d.b;
    allowed.insert(allowed.end(), {"min", "max"});
  } else {
    throw InputError(o.pointer("distribution"), "found \"" + law + "\", expected \"normal\", \"lognormal\" or \"uniform\"");
  }
  if (o.has("lower")) d.lower = o.number("lower", NumberRule::any, "");
  if (o.has("upper")) d.upper = o.number("upper", NumberRule::any, "");
  if (!(d.upper > d.lower))
    throw InputError(o.pointer("upper"), "found " + fmt(d.upper) + ", expected more than lower = " + fmt(d.lower));
  // A truncation that keeps (almost) nothing of the law: its quantiles are numerically meaningless.
  Distribution whole = d;  // the law without its truncation
  whole.lower = -std::numeric_limits<double>::infinity();
  whole.upper = std::numeric_limits<double>::infinity();
  double kept = 0.0;
  try {
    kept = whole.cdf(d.upper) - whole.cdf(d.lower);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.pointer("distribution"), std::string("found a law its distribution rejects: ") + e.what());
  }
  if (!(kept > 1e-6))
    throw InputError(o.has("lower") ? o.pointer("lower") : o.pointer("upper"),
                     "found a truncation that keeps less than 1e-6 of the law, expected bounds around its bulk");
  if (o.has("lower")) n["lower"] = d.lower;
  if (o.has("upper")) n["upper"] = d.upper;
  o.reject_unknown_keys(allowed);
  return d;
}

std::vector<std::string> tokens_of(const std::string& pointer) {
  std::vector<std::string> t;
  std::size_t at = 1;
  while (at <= pointer.size()) {
    const std::size_t next = std::min(pointer.find('/', at), pointer.size());
    std::string tok;  // RFC 6901: ~1 is '/', ~0 is '~'
    for (std::size_t k = at; k < next; ++k) {
      if (pointer[k] == '~' && k + 1 < next && (pointer[k + 1] == '0' || pointer[k + 1] == '1')) {
        tok.push_back(pointer[k + 1] == '1' ? '/' : '~');
        ++k;
      } else {
        tok.push_back(pointer[k]);
      }
    }
    t.push_back(tok);
    at = next + 1;
  }
  return t;
}

std::vector<std::vector<double>> parse_correlation(const json& j, const std::string& ptr, std::size_t d) {
  if (!j.is_array() || j.size() != d)
    throw InputError(ptr, "found " + describe_json(j) + ", expected a " + std::to_string(d) + " x " + std::to_string(d) +
                              " matrix (one row per parameter)");
  std::vector<std::vector<double>> r(d, std::vector<double>(d));
  for (std::size_t i = 0; i < d; ++i) {
    const std::string row = json_pointer_append(ptr, i);
    if (!j[i].is_array() || j[i].size() != d)
      throw InputError(row, "found " + describe_json(j[i]) + ", expected a row of " + std::to_string(d) + " numbers");
    for (std::size_t k = 0; k < d; ++k) {
      r[i][k] = checked_number(j[i][k], json_pointer_append(row, k), NumberRule::any, "");
      if (!(std::abs(r[i][k]) <= 1.0))
        throw InputError(json_pointer_append(row, k), "found " + fmt(r[i][k]) + ", expected a correlation in [-1, 1]");
    }
  }
  return r;
}

// An array index token (RFC 6901: digits, no leading zero): false for anything else or beyond 2^31.
bool index_of(const std::string& tok, std::size_t& out) {
  if (tok.empty() || tok.size() > 9 || tok.find_first_not_of("0123456789") != std::string::npos ||
      (tok.size() > 1 && tok[0] == '0'))
    return false;
  out = static_cast<std::size_t>(std::stoul(tok));
  return true;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// How the train group g of the campaign as written is solved.
std::string group_solver(const json& root, std::size_t g) {
  const json& grp = root.at("trains").at(g);
  if (grp.contains("solver") && grp["solver"].is_string()) return grp["solver"].get<std::string>();
  return grp.contains("interaction") && grp["interaction"] == true ? "interaction" : "moving_forces";
}

// Only what a bridge, track or vehicle is made of can be uncertain here: stiffnesses, masses, inertias,
// damping, axle loads. Geometry (spans, sleeper spacing, approach, lengths) and numerical settings
// (meshes, steps, cut-offs) would move the nominal rail window, sections and defects under the runs
// (prepare() and the outputs are the nominal campaign's), and a key the group's solver does not read
// would give a "probability" of a parameter that changes nothing. Returns why a pointer is refused, or "".
std::string refusal_of(const std::vector<std::string>& t, const json& root) {
  const std::string& leaf = t.back();
  const bool mass = ends_with(leaf, "_kg") || ends_with(leaf, "_kg_per_m");
  const bool stiffness_or_damping = ends_with(leaf, "_N_per_m") || ends_with(leaf, "_Ns_per_m") || ends_with(leaf, "_Nm2");
  std::size_t g = 0, k = 0;
  if (t[0] == "bridge" && t.size() >= 4 && t[1] == "decks") {
    // A viaduct's deck (issue 39): /bridge/decks/<d>/ EI_Nm2, mass_kg_per_m (or one span's), damping_ratio, a
    // support's stiffness, as a single bridge's.
    std::size_t d = 0;
    const json* deck = root.contains("bridge") && root["bridge"].is_object() && root["bridge"].contains("decks") &&
                               root["bridge"]["decks"].is_array() && index_of(t[2], d) && d < root["bridge"]["decks"].size()
                           ? &root["bridge"]["decks"][d]
                           : nullptr;
    if (!deck) return "not a deck of the viaduct";
    const std::vector<std::string> rest(t.begin() + 2, t.end());  // as the bridge's: [<d>, key, …]
    const bool per_span = rest.size() == 3 && index_of(rest[2], k);
    if ((rest.size() == 2 || per_span) && (rest[1] == "EI_Nm2" || rest[1] == "mass_kg_per_m"))
      return deck->is_object() && deck->contains("segments")
                 ? "EI_Nm2 or mass_kg_per_m of a deck given as \"segments\" (its EI and mass are per segment, which "
                   "uncertain parameters do not sample yet)"
                 : "";
    if (rest.size() == 2 && rest[1] == "damping_ratio") return "";
    if (rest.size() == 4 && rest[1] == "supports" && index_of(rest[2], k) && (rest[3] == "vertical" || rest[3] == "rotational"))
      return "";
    return "a deck key other than EI_Nm2, mass_kg_per_m, damping_ratio or a support's stiffness (geometry and meshes "
           "cannot be uncertain: the runs share the nominal rail, sections and defects)";
  }
  if (t[0] == "bridge") {
    const bool per_span = t.size() == 3 && index_of(t[2], k);
    if ((t.size() == 2 || per_span) && (t[1] == "EI_Nm2" || t[1] == "mass_kg_per_m")) {
      // A span of segments (issue 39) has its EI and mass in the segments: not sampled per span yet.
      if (root.contains("bridge") && root["bridge"].is_object() && root["bridge"].contains("segments"))
        return "EI_Nm2 or mass_kg_per_m of a bridge given as \"segments\" (its EI and mass are per segment, which "
               "uncertain parameters do not sample yet)";
      return "";
    }
    if (t.size() == 2 && t[1] == "damping_ratio") return "";
    if (t.size() == 4 && t[1] == "supports" && index_of(t[2], k) && (t[3] == "vertical" || t[3] == "rotational")) return "";
    return "a bridge key other than EI_Nm2, mass_kg_per_m, damping_ratio or a support's stiffness (geometry and meshes "
           "cannot be uncertain: the runs share the nominal rail, sections and defects)";
  }
  if (t[0] == "track") {
    if (t.size() != 2 || !(mass || stiffness_or_damping))
      return "a track key that is no stiffness, damping or mass (geometry and meshes cannot be uncertain)";
    bool fe = false;  // a group that models the track (FE or interaction); modal groups carry its mass only
    for (std::size_t i = 0; i < root.at("trains").size(); ++i) fe = fe || group_solver(root, i) != "modal";
    if (!fe && !mass)
      return "a track stiffness or damping, while every group is modal (the modal solver carries the track's mass only)";
    return "";
  }
  // /trains/<g>/modal/damping_ratio, /trains/<g>/trains/<t>/axles/<a>/load_N,
  // /trains/<g>/trains/<t>/train/vehicles/<v>/<key> (a preset or library train by its inline form).
  if (t.size() < 3 || !index_of(t[1], g) || g >= root.at("trains").size()) return "not a train group's key";
  const std::string solver = group_solver(root, g);
  if (t.size() == 4 && t[2] == "modal" && t[3] == "damping_ratio")
    return solver == "modal" ? "" : "a modal damping ratio in a group that is not modal";
  if (t.size() == 7 && t[2] == "trains" && t[4] == "axles" && leaf == "load_N") return "";
  const bool vehicle = t.size() >= 8 && t[2] == "trains" && t[t.size() - 3] == "vehicles";
  if (!vehicle) return "not a vehicle's, an axle's or a modal group's key";
  const bool inertia = ends_with(leaf, "_kgm2");
  if (!(mass || inertia || ends_with(leaf, "_N_per_m") || ends_with(leaf, "_Ns_per_m")))
    return "a vehicle key that is no mass, inertia, stiffness or damping (geometry cannot be uncertain)";
  if (solver != "interaction" && !mass)
    return "a suspension or inertia of a train the \"" + solver +
           "\" group runs as static axle loads (only its masses reach them; sample it in an interaction group)";
  return "";
}

// The pointer into the normalised campaign: "HSLM-A" there is its ten trains, so a train index after it
// moves by nine (campaign.cpp library_entries); everything else keeps its place.
std::string normalised_pointer(const std::string& pointer, const std::vector<std::string>& t, const json& root) {
  std::size_t g = 0, tr = 0;
  if (t[0] != "trains" || t.size() < 4 || t[2] != "trains" || !index_of(t[1], g) || !index_of(t[3], tr)) return pointer;
  const json& items = root.at("trains").at(g).at("trains");
  std::size_t moved = tr;
  for (std::size_t k = 0; k < tr && k < items.size(); ++k)
    if (items[k].is_string() && items[k] == "HSLM-A") moved += 9;
  if (moved == tr) return pointer;
  std::string out = "/trains/" + t[1] + "/trains/" + std::to_string(moved);
  for (std::size_t k = 4; k < t.size(); ++k) out += "/" + t[k];
  return out;
}

// "u<k><suffix>" (built by insert: GCC 12 warns falsely on "u" + std::string, PR 105329).
std::string run_name(std::size_t k, const std::string& suffix = "") {
  std::string name = std::to_string(k) + suffix;
  name.insert(name.begin(), 'u');
  return name;
}

void draw_runs(UncertainSpec& s) {
  const std::size_t d = s.parameters.size(), n = static_cast<std::size_t>(s.samples);
  // One design of 2d columns for A | B with sensitivity (the A columns are then the plain design's).
  std::vector<std::vector<double>> u = unit_design(s.design, n, static_cast<int>(s.sensitivity ? 2 * d : d), s.seed);
  std::vector<std::vector<double>> a(n), b(n);
  for (std::size_t k = 0; k < n; ++k) {
    a[k].assign(u[k].begin(), u[k].begin() + static_cast<long>(d));
    if (s.sensitivity) b[k].assign(u[k].begin() + static_cast<long>(d), u[k].end());
  }
  if (!s.correlation.empty()) a = correlate_uniforms(a, s.correlation);
  const auto values = [&](const std::vector<double>& row) {
    std::vector<double> x(d);
    for (std::size_t i = 0; i < d; ++i) x[i] = s.parameters[i].distribution.quantile(row[i]);
    return x;
  };
  s.runs.clear();
  for (std::size_t k = 0; k < n; ++k)
    s.runs.push_back(
        {UncertainRun::Role::A, static_cast<int>(k), -1, run_name(k), values(a[k]), s.join ? static_cast<int>(k) : -1});
  if (!s.sensitivity) return;
  for (std::size_t k = 0; k < n; ++k)
    s.runs.push_back(
        {UncertainRun::Role::B, static_cast<int>(k), -1, run_name(k, "b"), values(b[k]), s.join ? static_cast<int>(n + k) : -1});
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<double> row = a[k];
      row[i] = b[k][i];
      std::string column = std::to_string(i);
      column.insert(column.begin(), 'x');
      // The rail goes with A (a factor of its own, frozen like A's other columns).
      s.runs.push_back({UncertainRun::Role::AB, static_cast<int>(k), static_cast<int>(i), run_name(k, column), values(row),
                        s.join ? static_cast<int>(k) : -1});
    }
}

// /uncertain/parameters: each a numeric key of /bridge, /track or /trains with its law, once, named
// uniquely.
void parse_uncertain_parameters(const JsonObject& o, const json& root, UncertainSpec& s, json& norm) {
  const json& params = o.at("parameters");
  if (!params.is_array() || params.empty() || params.size() > static_cast<std::size_t>(max_parameters))
    throw InputError(o.pointer("parameters"), "found " + describe_json(params) + ", expected 1 to " +
                                                  std::to_string(max_parameters) + " uncertain parameters");
  norm["parameters"] = json::array();
  std::set<std::string> seen, names;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const JsonObject p(params[i], json_pointer_append(o.pointer("parameters"), i));
    UncertainParameter up;
    up.pointer = p.string("pointer");
    if (!(up.pointer.rfind("/bridge/", 0) == 0 || up.pointer.rfind("/track/", 0) == 0 || up.pointer.rfind("/trains/", 0) == 0))
      throw InputError(p.pointer("pointer"),
                       "found \"" + up.pointer + "\", expected a JSON pointer into /bridge, /track or /trains (a numeric key)");
    if (!seen.insert(up.pointer).second)
      throw InputError(p.pointer("pointer"), "found \"" + up.pointer + "\" twice, expected each parameter once");
    const std::vector<std::string> tok = tokens_of(up.pointer);
    if (root.contains("trains") && root["trains"].is_array())
      if (const std::string why = refusal_of(tok, root); !why.empty())
        throw InputError(p.pointer("pointer"),
                         "found \"" + up.pointer + "\", " + why + "; expected a stiffness, mass, inertia, damping or axle load");
    up.name = p.string_or("name", tok.back());
    if (!names.insert(up.name).second)
      throw InputError(p.has("name") ? p.pointer("name") : p.pointer("pointer"),
                       "found the name \"" + up.name + "\" twice, expected a unique name per parameter (give \"name\")");
    up.source = p.string_or("source", "");
    json pn = {{"pointer", normalised_pointer(up.pointer, tok, root)}, {"name", up.name}};
    up.distribution = parse_law(p, up.law, pn);
    pn["distribution"] = up.law;
    if (!up.source.empty()) pn["source"] = up.source;
    norm["parameters"].push_back(pn);
    s.parameters.push_back(std::move(up));
  }
}

// /uncertain/correlation: a symmetric matrix with 1 on its diagonal, independent parameters with the
// sensitivity design.
void parse_uncertain_correlation(const JsonObject& o, UncertainSpec& s, json& norm) {
  if (s.sensitivity)
    throw InputError(o.pointer("correlation"),
                     "found correlated parameters with \"sensitivity\", expected independent ones (Sobol' indices assume "
                     "independent inputs)");
  s.correlation = parse_correlation(o.at("correlation"), o.pointer("correlation"), s.parameters.size());
  for (std::size_t i = 0; i < s.correlation.size(); ++i)
    for (std::size_t k = 0; k < s.correlation.size(); ++k)
      if (s.correlation[i][k] != s.correlation[k][i] || (i == k && s.correlation[i][k] != 1.0))
        throw InputError(json_pointer_append(json_pointer_append(o.pointer("correlation"), i), k),
                         "found " + fmt(s.correlation[i][k]) + ", expected a symmetric matrix with 1 on its diagonal");
  norm["correlation"] = s.correlation;
}

// /uncertain/adaptive: the sample count doubled until the estimate's half width is reached (Sobol'
// designs only, not with the sensitivity design).
void parse_adaptive(const JsonObject& o, const std::string& design, UncertainSpec& s, json& norm) {
  const JsonObject a(o.at("adaptive"), o.pointer("adaptive"));
  AdaptiveSampling& ad = s.adaptive;
  ad.enabled = true;
  if (s.design != Design::sobol)
    throw InputError(o.pointer("design"), "found \"" + design +
                                              "\" with \"adaptive\", expected \"sobol\" (the first N points of a Latin "
                                              "hypercube of 2N are no Latin hypercube)");
  if (s.sensitivity)
    throw InputError(o.pointer("sensitivity"),
                     "found the sensitivity design with \"adaptive\", expected one of them (the pick-freeze design needs its N)");
  ad.check = a.string_or("check", ad.check);
  if (ad.check != "deck_acceleration" && ad.check != "passenger_comfort")
    throw InputError(a.pointer("check"), "found \"" + ad.check + "\", expected \"deck_acceleration\" or \"passenger_comfort\"");
  ad.estimate = a.string_or("estimate", ad.estimate);
  if (ad.estimate != "probability_of_exceedance" && ad.estimate != "characteristic")
    throw InputError(a.pointer("estimate"),
                     "found \"" + ad.estimate + "\", expected \"probability_of_exceedance\" or \"characteristic\"");
  ad.half_width = a.number("half_width", NumberRule::positive, ad.estimate == "characteristic" ? "m/s^2" : "");
  ad.max_samples = a.integer_or("max_samples", s.samples, 2);
  ad.initial_samples = a.integer_or("initial_samples", std::min(16, ad.max_samples), 2);
  if (ad.max_samples > max_samples)
    throw InputError(a.pointer("max_samples"),
                     "found " + std::to_string(ad.max_samples) + ", expected at most " + std::to_string(max_samples));
  if (ad.initial_samples > ad.max_samples)
    throw InputError(a.pointer("initial_samples"), "found " + std::to_string(ad.initial_samples) +
                                                       ", expected at most max_samples = " + std::to_string(ad.max_samples));
  if (s.samples > ad.max_samples)
    throw InputError(o.pointer("samples"), "found " + std::to_string(s.samples) +
                                               ", expected at most adaptive.max_samples = " + std::to_string(ad.max_samples));
  a.reject_unknown_keys({"check", "estimate", "half_width", "initial_samples", "max_samples"});
  norm["adaptive"] = {{"check", ad.check},
                      {"estimate", ad.estimate},
                      {"half_width", ad.half_width},
                      {"initial_samples", ad.initial_samples},
                      {"max_samples", ad.max_samples}};
}

}  // namespace

UncertainSpec parse_uncertain(const json& root, std::uint64_t default_seed, json& norm) {
  UncertainSpec s;
  const JsonObject o(root.at("uncertain"), "/uncertain");
  norm = json::object();
  parse_uncertain_parameters(o, root, s, norm);
  s.samples = o.integer_or("samples", 0, 2);
  if (s.samples > max_samples)
    throw InputError(o.pointer("samples"),
                     "found " + std::to_string(s.samples) + ", expected at most " + std::to_string(max_samples));
  if (!o.has("samples")) throw InputError(o.pointer("samples"), "found nothing, expected the number of samples N (>= 2)");
  const std::string design = o.string_or("design", "sobol");
  if (design == "sobol") s.design = Design::sobol;
  else if (design == "lhs") s.design = Design::lhs;
  else throw InputError(o.pointer("design"), "found \"" + design + "\", expected \"sobol\" or \"lhs\"");
  s.seed = o.has("seed") ? o.unsigned_integer("seed") : default_seed;
  const std::string irr = o.string_or("irregularities", "cross");
  if (irr != "cross" && irr != "join")
    throw InputError(o.pointer("irregularities"), "found \"" + irr + "\", expected \"cross\" or \"join\"");
  s.join = irr == "join";
  s.sensitivity = o.boolean_or("sensitivity", false);
  const int dims = static_cast<int>(s.parameters.size()) * (s.sensitivity ? 2 : 1);
  if (s.design == Design::sobol && dims > max_sobol_dimensions())
    throw InputError(o.pointer("design"), "found " + std::to_string(dims) + " Sobol' dimensions (parameters" +
                                              std::string(s.sensitivity ? " x 2 for the sensitivity design" : "") +
                                              "), expected at most " + std::to_string(max_sobol_dimensions()) + " (or \"lhs\")");
  if (o.has("correlation")) parse_uncertain_correlation(o, s, norm);
  s.confidence = o.number_or("confidence", 0.95, NumberRule::positive, "");
  if (!(s.confidence < 1.0 && s.confidence >= 0.5))
    throw InputError(o.pointer("confidence"), "found " + fmt(s.confidence) + ", expected a level in [0.5, 1)");
  // The characteristic value over the runs: a fractile (EN 1990 4.1.2: 95 %), whatever statistic the
  // checks take over realisations (a max over runs would grow with N).
  s.characteristic = o.string_or("characteristic", "p95");
  (void)parse_statistic(s.characteristic, o.pointer("characteristic"));
  s.bootstrap = o.integer_or("bootstrap", 1000, 100);
  if (s.bootstrap > 100000)
    throw InputError(o.pointer("bootstrap"), "found " + std::to_string(s.bootstrap) + ", expected at most 100000 resamples");
  if (o.has("adaptive")) parse_adaptive(o, design, s, norm);
  o.reject_unknown_keys({"parameters", "samples", "design", "seed", "irregularities", "sensitivity", "correlation", "confidence",
                         "characteristic", "bootstrap", "adaptive"});
  norm["samples"] = s.samples;
  norm["design"] = design;
  norm["seed"] = s.seed;
  norm["irregularities"] = irr;
  norm["sensitivity"] = s.sensitivity;
  norm["confidence"] = s.confidence;
  norm["bootstrap"] = s.bootstrap;
  norm["characteristic"] = s.characteristic;
  const std::size_t n_runs = static_cast<std::size_t>(s.samples) * (s.sensitivity ? s.parameters.size() + 2 : 1);
  if (n_runs > max_runs)
    throw InputError(o.pointer("samples"), "found " + std::to_string(n_runs) + " runs (samples" +
                                               std::string(s.sensitivity ? " x (parameters + 2)" : "") + "), expected at most " +
                                               std::to_string(max_runs));
  try {
    draw_runs(s);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.pointer("correlation"), e.what());
  }
  return s;
}

json campaign_of_run(const json& root, const UncertainSpec& spec, std::size_t r, const std::string& base_dir) {
  json doc = root;
  doc.erase("uncertain");
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const UncertainParameter& p = spec.parameters[i];
    const std::string where = "/uncertain/parameters/" + std::to_string(i) + "/pointer";
    const std::vector<std::string> tok = tokens_of(p.pointer);
    json* at = &doc;
    std::string path;
    for (std::size_t k = 0; k + 1 < tok.size(); ++k) {
      path += "/" + tok[k];
      if (at->is_array()) {
        std::size_t idx = 0;
        if (!index_of(tok[k], idx) || idx >= at->size())
          throw InputError(where, "found \"" + p.pointer + "\": " + path + " is not an element of the campaign");
        at = &(*at)[idx];
      } else if (at->is_object() && at->contains(tok[k])) {
        at = &(*at)[tok[k]];
      } else {
        throw InputError(where, "found \"" + p.pointer + "\": " + path + " is not in the campaign");
      }
      // A train or vehicle given by name (preset, library) is addressed through its inline form.
      const bool in_trains = tok[0] == "trains";
      if (in_trains && k == 3 && at->is_string()) {
        // "ICE2" in an interaction group: the multibody preset (elsewhere a name is an axle train).
        std::size_t g = 0;
        if (!index_of(tok[1], g) || group_solver(doc, g) != "interaction")
          throw InputError(where, "found \"" + p.pointer + "\": " + path +
                                      " names a train of axle loads, expected a pointer into an inline or multibody train");
        *at = json{{"name", at->get<std::string>()}, {"train", train_json(parse_train(*at, path, base_dir))}};
      } else if (in_trains && k == 4 && tok[4] == "train" && (at->is_string() || at->contains("library"))) {
        *at = train_json(parse_train(*at, path, base_dir));
      } else if (in_trains && k >= 6 && tok[k - 1] == "vehicles" && (at->is_string() || at->contains("preset"))) {
        // A preset vehicle: its keys made explicit (the entry's own keys and repeat kept).
        int repeat = 1;
        json inline_v = vehicle_json(parse_vehicle(*at, path, &repeat));
        if (at->is_object())
          for (const auto& [key, value] : at->items())
            if (key != "preset") inline_v[key] = value;
        *at = inline_v;
      }
    }
    const double value = spec.runs.at(r).values.at(i);
    if (at->is_array()) {  // the last token an index: one element of a per-span (or per-segment) list
      std::size_t idx = 0;
      if (!index_of(tok.back(), idx) || idx >= at->size() || !(*at)[idx].is_number())
        throw InputError(where, "found \"" + p.pointer + "\", expected a pointer to a number of the campaign");
      (*at)[idx] = value;
      continue;
    }
    if (!at->is_object()) throw InputError(where, "found \"" + p.pointer + "\", expected a pointer to a number of the campaign");
    json& leaf = (*at)[tok.back()];
    if (leaf.is_array()) {
      // One value for a list (as the normalised form writes EI_Nm2 or mass_kg_per_m given as one number):
      // every element, when they are all the same; otherwise the pointer must name the element.
      for (const json& e : leaf)
        if (!e.is_number() || e != leaf.front())
          throw InputError(where, "found \"" + p.pointer + "\", a list of different values, expected a pointer to one of them (" +
                                      p.pointer + "/0 …)");
      for (json& e : leaf) e = value;
      continue;
    }
    if (!leaf.is_null() && !leaf.is_number())
      throw InputError(where, "found \"" + p.pointer + "\", expected a pointer to a number of the campaign");
    leaf = value;
  }
  return doc;
}

namespace {
// An InputError's message without its "<pointer>: " prefix (the pointer is quoted separately).
std::string without_pointer(const InputError& e) {
  const std::string what = e.what(), prefix = e.pointer() + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}
}  // namespace

namespace {

// Each law's support against the input's valid range, whatever the sample drew: with every other
// parameter at its mean, the law's 1e-6 and 1 − 1e-6 quantiles must give campaigns the parser accepts.
// A normal damping ratio of mean 0.01 and c.o.v. 0.6 (5 % of it negative) was refused for some seeds
// and ran and passed for others.
void check_law_supports(const json& root, const UncertainSpec& s, const std::string& base_dir) {
  constexpr double tail = 1e-6;
  UncertainSpec probe = s;
  probe.runs.assign(1, UncertainRun{});
  UncertainRun& run = probe.runs[0];
  run.name = "probe";
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    for (double u : {tail, 1 - tail}) {
      run.values.clear();
      for (const UncertainParameter& p : s.parameters) run.values.push_back(p.distribution.mean());
      run.values[i] = s.parameters[i].distribution.quantile(u);
      try {
        (void)parse_campaign(campaign_of_run(root, probe, 0, base_dir), base_dir);
      } catch (const InputError& e) {
        if (e.pointer().rfind("/uncertain", 0) == 0) throw;
        throw InputError("/uncertain/parameters/" + std::to_string(i),
                         "found a law that reaches " + s.parameters[i].name + " = " + fmt(run.values[i]) + " (its " +
                             (u < 0.5 ? std::string("1e-6") : std::string("1 - 1e-6")) + " quantile), which is refused at " +
                             e.pointer() + ": " + without_pointer(e) +
                             "; expected a law inside the input's valid range (truncate it with lower/upper)");
      }
    }
}

}  // namespace

void add_uncertain_runs(Campaign& c, const json& root, const std::string& base_dir) {
  check_law_supports(root, c.uncertain, base_dir);
  // A modal group with its own damping ratio does not take the bridge's: said, since the parameter then
  // varies only the FE groups' damping (sample /trains/<g>/modal/damping_ratio for the modal group).
  for (const UncertainParameter& p : c.uncertain.parameters)
    if (p.pointer == "/bridge/damping_ratio")
      for (std::size_t g = 0; g < root.at("trains").size(); ++g) {
        const json& grp = root["trains"][g];
        if (grp.is_object() && grp.contains("modal") && grp["modal"].is_object() && grp["modal"].contains("damping_ratio"))
          c.uncertain.notes.push_back(
              "/trains/" + std::to_string(g) +
              "/modal/damping_ratio is given: the uncertain /bridge/damping_ratio does not reach the "
              "modal group \"" +
              grp.value("name", "") + "\" (its damping stays " +
              fmt(grp["modal"]["damping_ratio"].is_number() ? grp["modal"]["damping_ratio"].get<double>() : NAN) +
              "); make /trains/" + std::to_string(g) + "/modal/damping_ratio uncertain instead");
      }
  const UncertainSpec& s = c.uncertain;
  const std::size_t n_groups = c.groups.size();
  // Each run is a campaign of its own (its modal basis for n0, its extent checks: about 15 ms), parsed side
  // by side (issue 41: a 320-run study spent 5 s here on one core); taken in run order, so the first
  // refused run is named whatever the thread count.
  std::vector<Campaign> parsed(s.runs.size());
  std::vector<std::exception_ptr> refused(s.runs.size());
  each_in_parallel(static_cast<int>(s.runs.size()), [&](int r) {
    const auto k = static_cast<std::size_t>(r);
    try {
      parsed[k] = parse_campaign(campaign_of_run(root, s, k, base_dir), base_dir);
    } catch (...) {
      refused[k] = std::current_exception();  // named below, in run order
    }
  });
  for (std::size_t r = 0; r < s.runs.size(); ++r) {
    const UncertainRun& run = s.runs[r];
    Campaign rc;
    try {
      if (refused[r]) std::rethrow_exception(refused[r]);
      rc = std::move(parsed[r]);
    } catch (const InputError& e) {
      if (e.pointer().rfind("/uncertain", 0) == 0) throw;
      std::string values;
      for (std::size_t i = 0; i < s.parameters.size(); ++i)
        values += (i ? ", " : "") + s.parameters[i].name + " = " + fmt(run.values[i]);
      throw InputError("/uncertain/parameters",
                       "run " + run.name + " (" + values + ") gives a campaign that is refused at " + e.pointer() + ": " +
                           without_pointer(e) +
                           "; expected distributions inside the inputs' valid range (truncate them with lower/upper)");
    }
    BridgeVariant v;
    v.name = run.name;
    v.source = "uncertain parameters, run " + run.name;
    v.run = static_cast<int>(r);
    v.bridge = rc.bridge;
    v.track = rc.track;
    v.overrides = true;
    c.variants.push_back(v);
    c.variant_n0_hz.push_back(rc.n0_hz);
    c.variant_n3_hz.push_back(rc.n3_hz);
    c.variant_n3_torsion_hz.push_back(rc.variant_n3_torsion_hz.empty() ? 0.0 : rc.variant_n3_torsion_hz[0]);
    // Its modes up to the EN cut-off (the plan's count, without building each run's basis again: issue 41).
    c.variant_en_modes.push_back(rc.variant_en_modes.at(0));
    if (!c.variant_deck_n0_hz.empty()) c.variant_deck_n0_hz.push_back(rc.deck_n0_hz);  // a viaduct's decks (issue 39)
    const int vi = static_cast<int>(c.variants.size()) - 1;
    for (std::size_t g = 0; g < n_groups; ++g) {
      TrainGroup grp = rc.groups.at(g);
      // A deck of several tracks (issue 40): the run's group of each loaded track, named as a bound's
      // (<group>@<variant>@track<k>): "hslm@u3@track1".
      grp.name = grp.base_name + "@" + run.name + grp.name.substr(grp.base_name.size());
      grp.variant = vi;
      grp.run = static_cast<int>(r);
      grp.realisation = run.realisation;
      c.groups.push_back(std::move(grp));
    }
  }
}

}  // namespace viaduct::campaigns
