// `viaduct init -o CAMPAIGN.json --spans L1,L2,… --mass KG_PER_M (--EI NM2 | --n0 HZ) --bridge-type TYPE
//  --line-speed KMH [--deck ballasted|ballastless] [--name NAME] [--force]`: a starter campaign for the
// EN 1991-2 §6.4.6 dynamic check of one bridge under the ten HSLM-A trains (docs/tutorial.md). Every value
// it chooses is explained in the campaign's description and on stdout; the file is parsed back before it
// is written (a starter that `viaduct run` refuses is never written). Exit 0 written, 2 bad options.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/expansion.hpp"
#include "campaigns/store.hpp"
#include "commands.hpp"
#include "input/json_input.hpp"
#include "eurocode/damping.hpp"

namespace {

using json = nlohmann::json;
namespace eu = viaduct::eurocode;

struct InitOptions {
  std::string output, name, bridge_type, deck = "ballasted";
  std::vector<double> spans_m;
  double mass_kg_per_m = 0, EI_Nm2 = 0, n0_hz = 0, line_speed_kmh = 0;
  bool force = false;
};

eu::BridgeType bridge_type_of(const std::string& s) {
  for (auto t : {eu::BridgeType::steel_or_composite, eu::BridgeType::prestressed_concrete,
                 eu::BridgeType::filler_beam_or_reinforced_concrete})
    if (s == eu::to_string(t)) return t;
  throw viaduct::InputError("--bridge-type", "found \"" + s +
                                                 "\", expected steel_or_composite, prestressed_concrete or "
                                                 "filler_beam_or_reinforced_concrete (EN 1991-2 Table 6.6)");
}

// The largest round element of at most 1 m and L/20 that divides every span into whole elements.
double common_element_m(const std::vector<double>& spans) {
  const double shortest = *std::min_element(spans.begin(), spans.end());
  for (double h : {1.0, 0.75, 0.6, 0.5, 0.4, 0.3, 0.25, 0.2, 0.15, 0.125, 0.1, 0.05, 0.025}) {
    if (h > std::min(1.0, shortest / 20.0) + 1e-12) continue;
    bool whole = true;
    for (double L : spans) whole = whole && std::abs(L / h - std::round(L / h)) < 1e-9 * (L / h);
    if (whole) return h;
  }
  throw viaduct::InputError("--spans",
                            "found spans without a common element of 1, 0.75, 0.6, 0.5, … or 0.025 m, expected "
                            "spans that are whole multiples of one (e.g. 20 and 22.5 m share 0.5 m)");
}

json starter(const InitOptions& o, std::vector<std::string>& why) {
  using viaduct::format_number;
  if (o.spans_m.empty())
    throw viaduct::InputError("--spans", "found no span, expected the span lengths in m, e.g. --spans 20,20");
  for (double L : o.spans_m)
    if (!(L >= 0.5 && L <= 1000))
      throw viaduct::InputError("--spans", "found " + format_number(L) + " m, expected spans of 0.5 to 1000 m");
  if (!(o.mass_kg_per_m >= 10 && o.mass_kg_per_m <= 1e6))
    throw viaduct::InputError("--mass",
                              "found " + format_number(o.mass_kg_per_m) + ", expected the deck's mass per metre, 10 to 1e6 kg/m");
  if ((o.EI_Nm2 > 0) == (o.n0_hz > 0)) throw viaduct::InputError("--EI", "expected exactly one of --EI (N·m²) and --n0 (Hz)");
  if (!(o.line_speed_kmh >= 40 && o.line_speed_kmh <= 500))
    throw viaduct::InputError("--line-speed",
                              "found " + format_number(o.line_speed_kmh) + ", expected the line speed, 40 to 500 km/h");
  if (o.deck != "ballasted" && o.deck != "ballastless")
    throw viaduct::InputError("--deck", "found \"" + o.deck + "\", expected ballasted or ballastless");
  const eu::BridgeType type = bridge_type_of(o.bridge_type);
  const double longest = *std::max_element(o.spans_m.begin(), o.spans_m.end());
  double EI = o.EI_Nm2;
  if (o.n0_hz > 0) {
    // A simply supported span's first bending frequency n0 = (π / 2L²) √(EI/m), solved for EI; for
    // several spans from the longest (continuous decks are stiffer: check n0 with `viaduct modes`).
    EI = o.mass_kg_per_m * std::pow(2.0 * o.n0_hz * longest * longest / M_PI, 2);
    why.push_back("EI_Nm2 = " + format_number(EI) + " from n0 = " + format_number(o.n0_hz) + " Hz as a simply supported " +
                  format_number(longest) + " m span (n0 = π/(2L²)·√(EI/m))" +
                  (o.spans_m.size() > 1 ? "; the continuous deck's n0 will be higher: check it with `viaduct modes`" : ""));
  }
  const double zeta = eu::table_6_6_damping_ratio(type, longest);
  const double dzeta = eu::additional_damping_ratio(longest);
  why.push_back("damping_ratio = " + format_number(zeta) + ": EN 1991-2 Table 6.6 lower bound for " + o.bridge_type +
                " at L = " + format_number(longest) + " m" +
                (dzeta > 0 ? "; Eq. (6.13) would add Δζ = " + format_number(dzeta) +
                                 " for moving forces (L < 30 m): not added here, "
                                 "the modal HSLM check below takes Table 6.6 alone, the conservative choice"
                           : "; Δζ = 0 for L ≥ 30 m (Eq. 6.13)"));
  const double element = common_element_m(o.spans_m);
  why.push_back("element_m = " + format_number(element) + ": divides every span, at most 1 m and L/20");
  why.push_back("trains: the ten HSLM-A (EN 1991-2 6.4.6.1.1) on the modal solver, modes up to max(30 Hz, 1.5 n0, n3)");
  why.push_back("speeds: EN 1991-2 6.4.6.2, from 40 m/s to 1.2 × " + format_number(o.line_speed_kmh) +
                " km/h, refined around every resonance v = n0·D/i");
  why.push_back("checks: deck acceleration " + std::string(o.deck == "ballasted" ? "3.5" : "5") + " m/s² (" + o.deck +
                ", EN 1990 A2.4.4.2.1), Eq. (6.15) dynamic factor, L/600 under LM71, end rotation; determinant length = the "
                "longest span (check EN 1991-2 Table 6.2 for continuous decks)");
  why.push_back(
      "mass: give the deck's mass including ballast and track (the bare-bridge modal model carries no track); for "
      "ballasted decks add \"bounds\": \"en1991-2\" with a track model for the upper-mass bound of 6.4.6.3.2");
  std::string description = "Starter campaign written by `viaduct init`: EN 1991-2 §6.4.6 dynamic check under HSLM-A. ";
  for (const auto& w : why) description += w + ". ";
  const std::string name =
      o.name.empty() ? "bridge: " + format_number(longest) + " m, HSLM-A, " + format_number(o.line_speed_kmh) + " km/h line"
                     : o.name;
  return {{"schema", viaduct::campaigns::campaign_schema},
          {"name", name},
          {"description", description},
          {"bridge",
           {{"spans_m", o.spans_m},
            {"EI_Nm2", EI},
            {"mass_kg_per_m", o.mass_kg_per_m},
            {"damping_ratio", zeta},
            {"element_m", element}}},
          {"track", nullptr},
          {"trains",
           json::array({{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A"}}, {"modal", {{"damping_ratio", zeta}}}}})},
          {"speeds", {{"eurocode", {{"max_line_speed_kmh", o.line_speed_kmh}}}}},
          {"checks",
           {{"deck", o.deck == "ballasted" ? "ballasted" : "direct_fastening"},
            {"line_speed_kmh", o.line_speed_kmh},
            {"statistic", "max"},
            {"determinant_length_m", longest}}},
          {"max_cases", 20000}};
}

}  // namespace

void add_init_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("init", "Write a starter campaign for one bridge under HSLM-A (docs/tutorial.md)");
  static InitOptions o;
  cmd->add_option("-o,--output", o.output, "the campaign file to write")->required();
  cmd->add_option("--spans", o.spans_m, "span lengths in m, e.g. 20,20")->delimiter(',')->required();
  cmd->add_option("--mass", o.mass_kg_per_m, "deck mass per metre including ballast and track, kg/m")->required();
  cmd->add_option("--EI", o.EI_Nm2, "bending stiffness, N·m² (or --n0)");
  cmd->add_option("--n0", o.n0_hz, "first bending frequency, Hz (or --EI)");
  cmd->add_option("--bridge-type", o.bridge_type,
                  "steel_or_composite, prestressed_concrete or filler_beam_or_reinforced_concrete (Table 6.6)")
      ->required();
  cmd->add_option("--line-speed", o.line_speed_kmh, "maximum line speed, km/h")->required();
  cmd->add_option("--deck", o.deck, "ballasted (3.5 m/s²) or ballastless (5 m/s²)");
  cmd->add_option("--name", o.name, "campaign name");
  cmd->add_flag("--force", o.force, "overwrite an existing file");
  cmd->callback([] {
    viaduct::cli::run_guarded([] {
      if (std::filesystem::exists(o.output) && !o.force)
        throw viaduct::InputError("-o", "found an existing " + o.output + ", expected a new file (or --force to overwrite it)");
      std::vector<std::string> why;
      const json c = starter(o, why);
      // Parsed back as `viaduct run` will parse it: a starter is a valid campaign or it is not written.
      const viaduct::campaigns::Campaign parsed = viaduct::campaigns::parse_campaign(c);
      const std::size_t n = viaduct::campaigns::count_cases(parsed);
      viaduct::campaigns::write_file_atomically(o.output, c.dump(1) + "\n");
      std::printf("viaduct init: wrote %s (%zu cases, hash %s)\n", o.output.c_str(), n, parsed.hash.c_str());
      for (const auto& w : why) std::printf("  %s\n", w.c_str());
      std::printf("next: viaduct plan %s, then viaduct run %s -o DIR (docs/tutorial.md)\n", o.output.c_str(), o.output.c_str());
      return 0;
    });
  });
}
