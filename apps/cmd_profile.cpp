// `viaduct profile SPEC.json -o profile.csv [--stats] [--derivatives]`
//
// Reads a profile SPEC (format in docs/psd.md), generates realisation `realisation` of campaign
// `seed` with the psd library and writes x_m,z_m[,dz_dx,d2z_dx2_per_m] as CSV. The file is written
// atomically (temporary file in the same directory, then rename): on any error no output appears.
// Bad input prints "viaduct: input error at <JSON pointer> = <value found>: <what was expected>" and
// exits with status 2; a failed run (output not writable) exits with 3.
// --stats prints JSON to stdout: σ in D1, D2, D3 [mm] measured on the written profile, the PSD's
// band σ and the Welch estimate against the target S.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "commands.hpp"
#include "engine/json_input.hpp"
#include "engine/model_json.hpp"

#include "psd/bands.hpp"
#include "psd/defects.hpp"
#include "psd/errors.hpp"
#include "psd/quality.hpp"
#include "psd/realisation.hpp"
#include "psd/spectral.hpp"
#include "psd/spectrum.hpp"
#include "psd/variance.hpp"
#include "psd/welch.hpp"

namespace {

using json = nlohmann::json;
namespace psd = viaduct::psd;

// Bad user input in the SPEC: message = "<pointer> = <value>: <expected>".
struct SpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The run itself failed (output not writable, ...): exit status 3.
struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& pointer, const json& found, const std::string& expected) {
  std::string v = found.is_null() ? std::string("(missing)") : found.dump();
  if (v.size() > 80) v = v.substr(0, 77) + "...";
  throw SpecError(pointer + " = " + v + ": " + expected);
}

void check_keys(const json& obj, const std::string& ptr, const std::set<std::string>& allowed) {
  if (!obj.is_object()) fail(ptr.empty() ? "/" : ptr, obj, "expected a JSON object");
  for (const auto& [key, value] : obj.items()) {
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(ptr + "/" + key, value, "unknown key; allowed keys: " + list);
    }
  }
}

double number(const json& obj, const std::string& key, const std::string& ptr, bool positive) {
  const std::string p = ptr + "/" + key;
  if (!obj.contains(key)) fail(p, json(), "required number");
  const json& v = obj.at(key);
  if (!v.is_number()) fail(p, v, "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || (positive && !(d > 0.0))) fail(p, v, "expected a finite number > 0");
  return d;
}

std::uint64_t unsigned_integer(const json& obj, const std::string& key, const std::string& ptr) {
  const json& v = obj.at(key);
  if (!v.is_number_unsigned()) fail(ptr + "/" + key, v, "expected a non-negative integer");
  return v.get<std::uint64_t>();
}

struct Spec {
  psd::ProfileOptions options;
  std::uint64_t seed = 0;
  std::uint64_t realisation = 0;
  std::vector<psd::Defect> defects;
  bool target_from_quality = false;
};

psd::Spectrum parse_psd(const json& v) {
  if (v.is_string()) {
    try {
      return psd::make_preset(v.get<std::string>());
    } catch (const psd::InvalidInput& e) {
      const std::string w = e.what();
      fail("/psd", v, w.substr(w.find(": ") + 2));
    }
  }
  if (!v.is_object()) fail("/psd", v, "expected a preset name or {\"table\": [[n_cycles_per_m, S_m3], ...]}");
  check_keys(v, "/psd", {"table"});
  if (!v.contains("table") || !v.at("table").is_array())
    fail("/psd/table", v.value("table", json()), "expected an array of [n_cycles_per_m, S_m2_per_cycle_per_m]");
  std::vector<double> n, S;
  const json& t = v.at("table");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const json& row = t.at(i);
    if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number())
      fail("/psd/table/" + std::to_string(i), row, "expected [n_cycles_per_m, S_m2_per_cycle_per_m]");
    n.push_back(row[0].get<double>());
    S.push_back(row[1].get<double>());
  }
  try {
    return psd::make_table(n, S);
  } catch (const psd::InvalidInput& e) {
    const std::string w = e.what();
    const std::string ptr = "/" + e.field;
    const std::size_t row = e.field.rfind('/');
    json found = t;
    if (e.field.rfind("psd/table/", 0) == 0) found = t.at(std::stoul(e.field.substr(row + 1)));
    fail(ptr, found, w.substr(w.find(": ") + 2));
  }
}

Spec parse_spec(const json& j) {
  check_keys(j, "", {"psd", "length_m", "dx_m", "wavelength_m", "bands", "sigma_mm", "quality",
                     "scaling", "seed", "realisation", "defects", "period_m"});
  Spec s;
  psd::ProfileOptions& o = s.options;
  if (!j.contains("psd")) fail("/psd", json(), "required: a preset name or {\"table\": ...}");
  o.spectrum = parse_psd(j.at("psd"));
  o.length_m = number(j, "length_m", "", true);
  o.dx_m = number(j, "dx_m", "", true);
  if (j.contains("period_m")) o.period_m = number(j, "period_m", "", true);

  if (j.contains("wavelength_m") && j.contains("bands"))
    fail("/bands", j.at("bands"), "give either \"wavelength_m\" [min, max] or \"bands\", not both");
  if (j.contains("wavelength_m")) {
    const json& w = j.at("wavelength_m");
    if (!w.is_array() || w.size() != 2 || !w[0].is_number() || !w[1].is_number())
      fail("/wavelength_m", w, "expected [lambda_min_m, lambda_max_m]");
    const double a = w[0].get<double>(), b = w[1].get<double>();
    if (!(std::isfinite(a) && std::isfinite(b) && a > 0.0 && b > a))
      fail("/wavelength_m", w, "expected [lambda_min_m, lambda_max_m] with 0 < min < max");
    o.bands = {psd::user_band(a, b)};
  } else if (j.contains("bands")) {
    const json& b = j.at("bands");
    if (!b.is_array() || b.empty()) fail("/bands", b, "expected a non-empty array such as [\"D1\", \"D2\"]");
    o.bands.clear();
    for (std::size_t i = 0; i < b.size(); ++i) {
      const std::string p = "/bands/" + std::to_string(i);
      if (!b[i].is_string()) fail(p, b[i], "expected \"D1\", \"D2\" or \"D3\"");
      const std::string name = b[i].get<std::string>();
      if (name != "D1" && name != "D2" && name != "D3") fail(p, b[i], "expected \"D1\", \"D2\" or \"D3\"");
      for (std::size_t k = 0; k < i; ++k)
        if (b[k] == b[i]) fail(p, b[i], "band listed twice");
      o.bands.push_back(psd::band_by_name(name));
    }
  } else {
    fail("/bands", json(), "required: \"bands\" [\"D1\", ...] or \"wavelength_m\" [min, max]");
  }

  if (j.contains("sigma_mm") && j.contains("quality"))
    fail("/quality", j.at("quality"), "give either \"sigma_mm\" or \"quality\", not both");
  bool has_target = false;
  if (j.contains("sigma_mm")) {
    o.target_sigma_m = number(j, "sigma_mm", "", true) * 1e-3;  // mm at the edge → m
    has_target = true;
  } else if (j.contains("quality")) {
    const json& q = j.at("quality");
    check_keys(q, "/quality", {"en13848_class", "speed_kmh"});
    if (!q.contains("en13848_class") || !q.at("en13848_class").is_string())
      fail("/quality/en13848_class", q.value("en13848_class", json()), "expected \"A\" … \"E\"");
    const double v = number(q, "speed_kmh", "/quality", true);
    try {
      o.target_sigma_m = psd::quality_class_sigma_m(q.at("en13848_class").get<std::string>(), v);
    } catch (const psd::InvalidInput& e) {
      const std::string w = e.what();
      fail("/" + e.field, e.field == "quality/speed_kmh" ? q.at("speed_kmh")
                          : e.field == "quality" ? q : q.at("en13848_class"),
           w.substr(w.find(": ") + 2));
    }
    has_target = true;
    s.target_from_quality = true;
  }
  if (j.contains("scaling")) {
    const json& sc = j.at("scaling");
    const std::string v = sc.is_string() ? sc.get<std::string>() : "";
    if (v == "scale_psd") o.scaling = psd::Scaling::scale_psd;
    else if (v == "scale_exact") o.scaling = psd::Scaling::scale_exact;
    else if (v == "none") o.scaling = psd::Scaling::none;
    else fail("/scaling", sc, "expected \"scale_psd\", \"scale_exact\" or \"none\"");
    if (has_target && o.scaling == psd::Scaling::none)
      fail("/scaling", sc, "a sigma_mm or quality target needs \"scale_psd\" or \"scale_exact\"");
    if (!has_target && o.scaling != psd::Scaling::none)
      fail("/scaling", sc, "scaling needs a target: give \"sigma_mm\" or \"quality\"");
  } else if (has_target) {
    fail("/scaling", json(), "required with a sigma target: \"scale_psd\" (sigma in D1 on average) or"
                             " \"scale_exact\" (sigma in D1 exact per realisation)");
  }

  if (!j.contains("seed")) fail("/seed", json(), "required non-negative integer (campaign seed)");
  s.seed = unsigned_integer(j, "seed", "");
  if (j.contains("realisation")) s.realisation = unsigned_integer(j, "realisation", "");

  if (j.contains("defects")) {
    const json& d = j.at("defects");
    if (!d.is_array()) fail("/defects", d, "expected an array of {type, x_m, length_m, depth_mm}");
    for (std::size_t i = 0; i < d.size(); ++i) {
      const std::string p = "/defects/" + std::to_string(i);
      check_keys(d[i], p, {"type", "x_m", "length_m", "depth_mm"});
      psd::Defect def;
      const json t = d[i].value("type", json());
      if (t == "dip") def.shape = psd::DefectShape::dip;
      else if (t == "bump") def.shape = psd::DefectShape::bump;
      else fail(p + "/type", t, "expected \"dip\" or \"bump\"");
      def.centre_m = number(d[i], "x_m", p, false);
      def.length_m = number(d[i], "length_m", p, true);
      def.depth_m = number(d[i], "depth_mm", p, true) * 1e-3;  // mm → m
      s.defects.push_back(def);
    }
  }
  return s;
}

// Library input errors carry the spec key path: turn them into a JSON pointer with the value.
[[noreturn]] void rethrow_library(const psd::InvalidInput& e, const json& j, const Spec& s) {
  std::string ptr = "/" + e.field;
  if (e.field == "sigma_mm" && s.target_from_quality) ptr = "/quality";
  json found;
  try {
    found = j.at(json::json_pointer(ptr));
  } catch (const std::exception&) {
    found = json();
  }
  std::string w = e.what();
  w = w.substr(w.find(": ") + 2);
  // The library message starts with the value it found ("0.5 m: ..."); the pointer line shows it.
  const std::size_t colon = w.find(": ");
  if (!found.is_null() && colon != std::string::npos) {
    char* end = nullptr;
    std::strtod(w.c_str(), &end);
    if (end != w.c_str() && (w.compare(static_cast<std::size_t>(end - w.c_str()), 2, ": ") == 0 ||
                             w.compare(static_cast<std::size_t>(end - w.c_str()), 4, " m: ") == 0))
      w = w.substr(colon + 2);
  }
  fail(ptr, found, w);
}

void write_csv_atomically(const std::string& path, const psd::Profile& p, bool derivatives) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() /
                       (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw RunFailure("-o " + path + ": cannot open " + tmp.string() + " for writing");
    std::fputs(derivatives ? "x_m,z_m,dz_dx,d2z_dx2_per_m\n" : "x_m,z_m\n", f);
    for (std::size_t i = 0; i < p.z_m.size(); ++i) {
      const double x = static_cast<double>(i) * p.dx_m;
      if (derivatives)
        std::fprintf(f, "%.10g,%.17g,%.17g,%.17g\n", x, p.z_m[i], p.dz_dx[i], p.d2z_dx2_per_m[i]);
      else
        std::fprintf(f, "%.10g,%.17g\n", x, p.z_m[i]);
    }
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    std::fclose(f);
    if (!ok) {
      fs::remove(tmp);
      throw RunFailure("-o " + path + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp);
    throw RunFailure("-o " + path + ": cannot rename temporary file: " + ec.message());
  }
}

json stats_json(const Spec& s, const psd::SynthesisPlan& plan, const psd::Profile& p) {
  const psd::ProfileOptions& o = s.options;
  json out;
  json measured, from_psd;
  for (const psd::Band& b : {psd::band_D1(), psd::band_D2(), psd::band_D3()}) {
    measured[b.name] = psd::band_sigma_sampled(p.z_m, p.dx_m, b) * 1e3;
    // σ the PSD gives in the band if it were synthesised (gain of scale_psd included).
    try {
      from_psd[b.name] = std::sqrt(plan.psd_gain * psd::variance(o.spectrum, b)) * 1e3;
    } catch (const psd::InvalidInput&) {
      from_psd[b.name] = nullptr;  // band outside a table's range
    }
  }
  json synthesised = json::array();
  for (const auto& b : o.bands)
    synthesised.push_back({{"name", b.name}, {"lambda_min_m", b.lambda_min_m}, {"lambda_max_m", b.lambda_max_m}});
  out["bands_synthesised"] = synthesised;
  out["sigma_measured_mm"] = measured;
  out["sigma_psd_mm"] = from_psd;
  out["note"] = "sigma_measured_mm: DFT band filter of the written profile (defects included);"
                " bands not synthesised measure ~0. sigma_psd_mm: sqrt of the band integral of the"
                " (scaled) PSD.";
  if (o.scaling != psd::Scaling::none) {
    out["target_sigma_D1_mm"] = o.target_sigma_m * 1e3;
    out["scaling"] = o.scaling == psd::Scaling::scale_psd ? "scale_psd" : "scale_exact";
  }
  out["seed"] = s.seed;
  out["realisation"] = s.realisation;

  // Welch estimate against the target S (= gain · S, times scale_factor² under scale_exact).
  std::size_t M = (p.z_m.size() / 4) & ~std::size_t{1};
  json w;
  if (M >= 16) {
    const psd::WelchEstimate e = psd::welch(p.z_m, p.dx_m, M, 0.5);
    const double f = plan.psd_gain * p.scale_factor * p.scale_factor;
    json bins = json::array();
    std::vector<double> log_ratio;
    for (std::size_t k = 1; k < e.n_cpm.size(); ++k) {
      const double n = e.n_cpm[k];
      bool in = false;
      for (const auto& b : o.bands) in = in || psd::contains(b, n);
      if (!in) continue;
      const double target = f * psd::evaluate(o.spectrum, n);
      bins.push_back({{"n_cycles_per_m", n}, {"S_welch_m3", e.S_m3[k]}, {"S_target_m3", target}});
      log_ratio.push_back(std::log(e.S_m3[k] / target));
    }
    w["segment_m"] = static_cast<double>(M) * p.dx_m;
    w["n_segments"] = e.n_segments;
    w["relative_standard_error"] = 1.0 / std::sqrt(0.95 * static_cast<double>(e.n_segments));
    w["bins"] = bins;
    if (!log_ratio.empty()) {
      std::sort(log_ratio.begin(), log_ratio.end());
      w["median_ratio_welch_to_target"] = std::exp(log_ratio[log_ratio.size() / 2]);
    }
  } else {
    w["note"] = "profile too short for a Welch estimate (needs >= 64 samples)";
  }
  out["welch"] = w;
  return out;
}

int run(const std::string& spec_path, const std::string& out_path, bool stats, bool derivatives) {
  // The one strict reader (engine/model_json.hpp): a regular file of bounded size, no NUL, no duplicate
  // key, no 1e999 (issue 18: a folder gave "basic_filebuf::underflow", a FIFO hung).
  json j;
  try {
    j = viaduct::read_json_file(spec_path);
  } catch (const viaduct::InputError& e) {
    throw SpecError(spec_path + ": " + (e.pointer().empty() ? std::string(e.what()).substr(2) : std::string(e.what())));
  }
  Spec s = parse_spec(j);
  s.options.derivatives = derivatives;
  psd::SynthesisPlan plan;
  psd::Profile p;
  try {
    plan = psd::make_plan(s.options);
    p = psd::realise(plan, s.seed, s.realisation);
    psd::add_defects(s.defects, p);
  } catch (const psd::InvalidInput& e) {
    rethrow_library(e, j, s);
  }
  json st;
  if (stats) st = stats_json(s, plan, p);
  write_csv_atomically(out_path, p, derivatives);
  if (stats) std::cout << st.dump(2) << "\n";
  return 0;
}

}  // namespace

void add_profile_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "profile", "Generate a random track-irregularity profile from a SPEC (docs/psd.md)");
  auto spec = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto stats = std::make_shared<bool>(false);
  auto derivatives = std::make_shared<bool>(false);
  cmd->add_option("spec", *spec, "profile SPEC (JSON)")->required();
  cmd->add_option("-o,--output", *out, "output CSV: x_m,z_m[,dz_dx,d2z_dx2_per_m]")->required();
  cmd->add_flag("--stats", *stats, "print sigma in D1/D2/D3 and the Welch estimate as JSON");
  cmd->add_flag("--derivatives", *derivatives, "also write z' and z'' (spectral)");
  cmd->callback([spec, out, stats, derivatives]() {
    try {
      run(*spec, *out, *stats, *derivatives);
      viaduct::cli::command_exit_status() = 0;
    } catch (const SpecError& e) {
      std::cerr << "viaduct: input error at " << e.what() << "\n";
      viaduct::cli::command_exit_status() = 2;  // exit-status contract: 2 = bad input
    } catch (const psd::InvalidInput& e) {
      std::cerr << "viaduct: input error at /" << e.what() << "\n";
      viaduct::cli::command_exit_status() = 2;
    } catch (const std::exception& e) {
      std::cerr << "viaduct: run failed: " << e.what() << "\n";
      viaduct::cli::command_exit_status() = 3;  // 3 = run failed
    }
  });
}
