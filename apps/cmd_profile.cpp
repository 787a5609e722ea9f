// `viaduct profile SPEC.json -o profile.csv [--stats] [--derivatives]`
//
// Reads a profile SPEC (format in docs/psd.md), generates realisation `realisation` of campaign
// `seed` with the psd library and writes x_m,z_m[,dz_dx,d2z_dx2_per_m] as CSV. The file is written
// atomically (temporary file in the same directory, then rename): on any error no output appears.
// Bad input prints "viaduct: input error at <JSON pointer>: found <value>, expected <…>" (apps/run_guarded.cpp,
// as every command) and exits with status 2; a failed run (output not writable) exits with 3.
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
#include "input/json_input.hpp"
#include "input/json_file.hpp"

#include "psd/bands.hpp"
#include "psd/defects.hpp"
#include "psd/errors.hpp"
#include "psd/profile_spec.hpp"
#include "psd/quality.hpp"
#include "psd/realisation.hpp"
#include "psd/spectral.hpp"
#include "psd/spectrum.hpp"
#include "psd/variance.hpp"
#include "psd/welch.hpp"

namespace {

using json = nlohmann::json;
namespace psd = viaduct::psd;

// The run itself failed (output not writable, ...): exit status 3.
struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using psd::ProfileSpec;

void write_csv_atomically(const std::string& path, const psd::Profile& p, bool derivatives) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw RunFailure("-o " + path + ": cannot open " + tmp.string() + " for writing");
    std::fputs(derivatives ? "x_m,z_m,dz_dx,d2z_dx2_per_m\n" : "x_m,z_m\n", f);
    for (std::size_t i = 0; i < p.z_m.size(); ++i) {
      const double x = static_cast<double>(i) * p.dx_m;
      if (derivatives) std::fprintf(f, "%.10g,%.17g,%.17g,%.17g\n", x, p.z_m[i], p.dz_dx[i], p.d2z_dx2_per_m[i]);
      else std::fprintf(f, "%.10g,%.17g\n", x, p.z_m[i]);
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

json stats_json(const ProfileSpec& s, const psd::SynthesisPlan& plan, const psd::Profile& p) {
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
  out["note"] =
      "sigma_measured_mm: DFT band filter of the written profile (defects included);"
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
  // The one strict reader (input/json_file.hpp): a regular file of bounded size, no NUL, no duplicate
  // key, no 1e999 (issue 18: a folder gave "basic_filebuf::underflow", a FIFO hung).
  const json j = viaduct::read_json_file(spec_path);
  ProfileSpec s = psd::parse_profile_spec(j);
  s.options.derivatives = derivatives;
  psd::SynthesisPlan plan;
  psd::Profile p;
  try {
    plan = psd::make_plan(s.options);
    p = psd::realise(plan, s.seed, s.realisation);
    psd::add_defects(s.defects, p);
  } catch (const psd::InvalidInput& e) {
    psd::rethrow_spec_error(e, j, s);
  }
  json st;
  if (stats) st = stats_json(s, plan, p);
  write_csv_atomically(out_path, p, derivatives);
  if (stats) std::cout << st.dump(2) << "\n";
  return 0;
}

}  // namespace

void add_profile_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("profile", "Generate a random track-irregularity profile from a SPEC (docs/psd.md)");
  auto spec = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto stats = std::make_shared<bool>(false);
  auto derivatives = std::make_shared<bool>(false);
  cmd->add_option("spec", *spec, "profile SPEC (JSON)")->required();
  cmd->add_option("-o,--output", *out, "output CSV: x_m,z_m[,dz_dx,d2z_dx2_per_m]")->required();
  cmd->add_flag("--stats", *stats, "print sigma in D1/D2/D3 and the Welch estimate as JSON");
  cmd->add_flag("--derivatives", *derivatives, "also write z' and z'' (spectral)");
  // Exit status as every command (apps/run_guarded.cpp): 2 bad input (InputError at its pointer), 3 a
  // failed run.
  cmd->callback(
      [spec, out, stats, derivatives]() { viaduct::cli::run_guarded([&] { return run(*spec, *out, *stats, *derivatives); }); });
}
