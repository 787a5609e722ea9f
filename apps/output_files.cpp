#include "output_files.hpp"

#include "engine/build_info.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace viaduct::cli {

void ensure_output_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error("cannot create output folder \"" + dir.string() + "\": " + ec.message());
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  viaduct::write_file_atomically(path, content);  // input/output_safety.hpp
}

nlohmann::json passage_summary_json(const StructureModel& model, const PassageResult& r) {
  using nlohmann::json;
  json s;
  s["analysis"] = r.analysis;
  s["dofs"] = r.dofs;
  s["steps"] = r.steps;
  s["dt_s"] = r.dt_s;
  if (!r.solver.dt_rule.empty()) s["dt_rule"] = r.solver.dt_rule;  // chosen, not given (issue 38)
  // The time integrator the passage ran with (docs/interaction.md): Newmark β, γ, or Bossak from ρ∞.
  json ti = {{"scheme", scheme_name(r.solver.family)},
             {"newmark_beta", r.solver.newmark_beta},
             {"newmark_gamma", r.solver.newmark_gamma}};
  if (r.solver.family != TimeScheme::newmark) {
    ti["rho_infinity"] = r.solver.rho_infinity;
    ti["alpha_m"] = r.solver.alpha_m();
  }
  if (r.solver.alpha_f() != 0.0) ti["alpha_f"] = r.solver.alpha_f();
  s["time_integration"] = ti;
  s["duration_s"] = r.duration_s;
  s["speed_kmh"] = r.speed_m_per_s * 3.6;
  s["wall_time_s"] = r.wall_time_s;
  s["ns_per_dof_step"] = r.steps > 0 ? 1e9 * r.wall_time_s / (double(r.dofs) * r.steps) : 0.0;
  s["bridge_length_m"] = model.bridge_beam().x_end();
  s["track"] = model.has_track() ? json(model.track_input()->preset) : json(nullptr);
  s["rayleigh"] = {{"alpha_per_s", r.rayleigh.alpha_per_s},
                   {"beta_s", r.rayleigh.beta_s},
                   {"target_damping_ratio", r.rayleigh.target_ratio},
                   {"fitted_at_hz", {r.rayleigh.frequency_i_hz, r.rayleigh.frequency_j_hz}}};
  if (model.n_decks() > 1) {  // a viaduct (issue 39): each deck's own fit, for its own ratio
    s["deck_rayleigh"] = json::array();
    for (const RayleighFit& f : model.deck_rayleigh())
      s["deck_rayleigh"].push_back({{"alpha_per_s", f.alpha_per_s},
                                    {"beta_s", f.beta_s},
                                    {"target_damping_ratio", f.target_ratio},
                                    {"fitted_at_hz", {f.frequency_i_hz, f.frequency_j_hz}}});
  }
  json sections = json::array();
  for (const auto& e : r.sections)
    sections.push_back({{"x_m", e.x_m},
                        {"max_abs_displacement_m", e.max_abs_displacement_m},
                        {"min_displacement_m", e.min_displacement_m},
                        {"max_abs_velocity_ms", e.max_abs_velocity_ms},
                        {"max_abs_acceleration_ms2", e.max_abs_acceleration_ms2},
                        {"max_abs_bending_moment_Nm", e.max_abs_bending_moment_Nm},
                        {"max_bending_moment_Nm", e.max_bending_moment_Nm},
                        {"min_bending_moment_Nm", e.min_bending_moment_Nm}});
  if (r.shear)  // issue 39 item 3: outputs.shear
    for (std::size_t k = 0; k < r.sections.size(); ++k) {
      sections[k]["max_abs_shear_N"] = r.sections[k].max_abs_shear_N;
      sections[k]["max_abs_shear_left_N"] = r.sections[k].max_abs_shear_left_N;
      sections[k]["max_abs_shear_right_N"] = r.sections[k].max_abs_shear_right_N;
    }
  s["sections"] = sections;
  if (!r.supports.empty()) {  // outputs.reactions
    json supports = json::array();
    for (const auto& e : r.supports)
      supports.push_back({{"x_m", e.x_m}, {"max_reaction_N", e.max_reaction_N}, {"min_reaction_N", e.min_reaction_N}});
    s["supports"] = supports;
  }
  json rail = json::array();
  for (const auto& e : r.rail_sections)
    rail.push_back(
        {{"x_m", e.x_m}, {"max_abs_displacement_m", e.max_abs_displacement_m}, {"min_displacement_m", e.min_displacement_m}});
  s["rail_sections"] = rail;
  s["warnings"] = r.warnings;
  if (r.analysis == "interaction") {
    json vehicles = json::array();
    for (const auto& v : r.vehicles)
      vehicles.push_back({{"name", v.name},
                          {"max_abs_body_acceleration_ms2", v.max_abs_body_acceleration_ms2},
                          {"max_abs_bogie_acceleration_ms2", v.max_abs_bogie_acceleration_ms2},
                          {"min_contact_force_N", v.min_contact_force_N},
                          {"max_contact_force_N", v.max_contact_force_N},
                          {"max_unloading_ratio", v.max_unloading_ratio}});
    s["vehicles"] = vehicles;
    // Rigid contact cannot separate: a tensile contact force makes the result physically suspect.
    s["contact_loss"] = r.contact_loss.occurred ? json{{"occurred", true},
                                                       {"t_s", r.contact_loss.t_s},
                                                       {"wheel", r.contact_loss.wheel},
                                                       {"force_N", r.contact_loss.force_N},
                                                       {"warning",
                                                        "tensile wheel-rail force: rigid contact would have separated; "
                                                        "results after this time are physically suspect"}}
                                                : json{{"occurred", false}};
    // The passage's energy balance (engine/energy_balance.hpp): numerical_J > 0 is numerical dissipation.
    const EnergyBalance& e = r.energy;
    s["energy"] = {{"input_J", e.input_J},
                   {"gravity_J", e.gravity_J},
                   {"kinetic_J", e.kinetic_J},
                   {"strain_J", e.strain_J},
                   {"dissipated_J", e.dissipated_J},
                   {"numerical_J", e.numerical_J},
                   {"relative_error", e.relative_error},
                   {"max_created_J", e.max_created_J},
                   {"max_created_t_s", e.max_created_t_s}};
  }
  return s;
}

std::string history_csv(const History& h) {
  std::string out;
  for (std::size_t c = 0; c < h.columns.size(); ++c) out += (c ? "," : "") + h.columns[c];
  out += '\n';
  char buf[32];
  const std::size_t nc = h.columns.size();
  for (std::size_t r = 0; r < h.n_rows(); ++r) {
    for (std::size_t c = 0; c < nc; ++c) {
      std::snprintf(buf, sizeof buf, c ? ",%.9g" : "%.9g", h.values[r * nc + c]);
      out += buf;
    }
    out += '\n';
  }
  return out;
}

void refuse_campaign_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const char* name : {"results.sqlite", "campaign.json", "cases.csv", "shard.json"})
    if (std::filesystem::exists(std::filesystem::symlink_status(dir / name, ec)))
      throw InputError("-o", "found " + (dir / name).string() +
                                 ": the folder holds a campaign's run, expected a folder of the passage's own (its "
                                 "summary.json would be overwritten)");
  const std::filesystem::path summary = dir / "summary.json";
  if (!std::filesystem::exists(std::filesystem::symlink_status(summary, ec))) return;
  bool passage = false;
  try {
    if (!std::filesystem::is_regular_file(summary, ec)) throw std::runtime_error("not a regular file");  // a FIFO hangs
    std::ifstream in(summary, std::ios::binary);
    const nlohmann::json j = nlohmann::json::parse(in);
    passage = j.is_object() && j.contains("analysis") && !j.contains("verdicts");
  } catch (const std::exception&) {
  }
  if (!passage)
    throw InputError("-o", "found " + summary.string() +
                               ", which is not a passage's summary (a campaign's, or another file), expected a folder "
                               "without one or a folder of an earlier `viaduct simulate`: it would be overwritten");
}

void write_passage_outputs(const std::filesystem::path& dir, const StructureModel& model, const PassageResult& r) {
  refuse_campaign_folder(dir);
  ensure_output_folder(dir);
  write_file_atomically(dir / "history.csv", history_csv(r.history));
  nlohmann::json s = passage_summary_json(model, r);
  s["provenance"] = run_provenance(1, 1);  // what produced it (issue 19); a passage runs on one thread
  write_file_atomically(dir / "summary.json", s.dump(2) + "\n");
}

}  // namespace viaduct::cli
