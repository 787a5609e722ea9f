#include "engine/track_presets.hpp"

#include <map>
#include <stdexcept>

namespace viaduct {
namespace {

TrackInput zhai2004() {
  // Zhai, Wang & Lin (2004), J. Sound Vib. 270:673–683, Table 1 (per rail), as ported in TTB-2D
  // TrackProp_Zhai_et_al_*.m (../shared/reference/eurocode-and-data.md §6.2).
  TrackInput t;
  t.preset = "zhai2004";
  const double E_rail = 2.059e11, I_rail = 3.217e-5, m_rail = 60.64;  // Chinese 60 kg/m rail, one rail
  t.rail_EI_Nm2 = 2.0 * E_rail * I_rail;                              // two rails in the planar model
  t.rail_mass_kg_per_m = 2.0 * m_rail;
  t.sleeper_spacing_m = 0.60;
  t.sleeper_mass_kg = 2.0 * 125.5;  // 125.5 kg per rail seat, doubled as in TTB-2D
  t.pad_stiffness_N_per_m = 6.5e7;
  t.pad_damping_Ns_per_m = 7.5e4;
  t.ballast_mass_kg = 531.4;
  t.ballast_stiffness_N_per_m = 137.75e6;
  t.ballast_damping_Ns_per_m = 5.88e4;
  t.subballast_stiffness_N_per_m = 77.5e6;
  t.subballast_damping_Ns_per_m = 3.115e4;
  t.under_sleeper_pad_stiffness_N_per_m = 120e6;  // no-ballast option on the bridge (TTB-2D)
  t.under_sleeper_pad_damping_Ns_per_m = 60e4;
  return t;
}

TrackInput zhai2004_both_seats() {
  TrackInput t = zhai2004();
  t.preset = "zhai2004_both_seats";
  for (double* v : {&t.pad_stiffness_N_per_m, &t.pad_damping_Ns_per_m, &t.ballast_mass_kg, &t.ballast_stiffness_N_per_m,
                    &t.ballast_damping_Ns_per_m, &t.subballast_stiffness_N_per_m, &t.subballast_damping_Ns_per_m,
                    &t.under_sleeper_pad_stiffness_N_per_m, &t.under_sleeper_pad_damping_Ns_per_m})
    *v *= 2.0;
  return t;
}

const std::map<std::string, RailSection>& rails() {
  // EN 13674-1 catalogue (British Steel), via xc bs_en_13674-1_rail_sections.json; E = 210 GPa.
  static const std::map<std::string, RailSection> r = {
      {"UIC60", {210e9, 3055e-8, 60.34}}, {"60E1", {210e9, 3038e-8, 60.21}}, {"60E2", {210e9, 3022e-8, 60.03}},
      {"UIC54", {210e9, 2346e-8, 54.43}}, {"54E1", {210e9, 2338e-8, 54.77}},
  };
  return r;
}

}  // namespace

std::vector<std::string> track_preset_names() { return {"zhai2004", "zhai2004_both_seats"}; }

TrackInput track_preset(const std::string& name) {
  if (name == "zhai2004") return zhai2004();
  if (name == "zhai2004_both_seats") return zhai2004_both_seats();
  std::string known;
  for (const auto& n : track_preset_names()) known += (known.empty() ? "" : ", ") + ("\"" + n + "\"");
  throw std::invalid_argument("unknown track preset \"" + name + "\": expected one of " + known);
}

std::vector<std::string> rail_section_names() {
  std::vector<std::string> n;
  for (const auto& [k, v] : rails()) n.push_back(k);
  return n;
}

RailSection rail_section(const std::string& name) {
  auto it = rails().find(name);
  if (it == rails().end()) {
    std::string known;
    for (const auto& n : rail_section_names()) known += (known.empty() ? "" : ", ") + ("\"" + n + "\"");
    throw std::invalid_argument("unknown rail \"" + name + "\": expected one of " + known);
  }
  return it->second;
}

}  // namespace viaduct
