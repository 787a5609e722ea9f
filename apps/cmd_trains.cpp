// viaduct trains [--json]: the train library of eurocode/trains.hpp (HSLM-A1 … A10 and the real trains
// with a public axle list), with axle count, length, total load, multibody availability and source, plus
// the trains that are not available and why.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"
#include "eurocode/trains.hpp"

namespace {

// A preset's source status in plain words (issue 19), from the verification tags of
// ../shared/reference/eurocode-and-data.md that the source strings carry: [V2] two independent
// implementations agree, [V] one does; otherwise the values are as published, not cross-checked here.
std::string source_status(const std::string& source) {
  if (source.find("[V2") != std::string::npos) return "confirmed by two independent sources";
  if (source.find("[V]") != std::string::npos || source.find("[Vs]") != std::string::npos)
    return "confirmed by one independent source";
  return "as published in the source named, not cross-checked";
}

nlohmann::json library_json() {
  using namespace viaduct::eurocode;
  nlohmann::json out;
  nlohmann::json trains = nlohmann::json::array();
  for (const TrainDefinition& t : train_library()) {
    nlohmann::json j;
    j["name"] = t.name;
    j["axles"] = t.axles.size();
    j["length_m"] = train_length_m(t.axles);
    j["total_load_kN"] = train_total_load_N(t.axles) / 1e3;
    j["has_multibody"] = t.multibody == MultibodyModel::available;
    j["multibody_model"] =
        to_string(t.multibody);  // "none", "planned" or "available" (a multibody preset in engine/vehicle_presets.cpp)
    j["source"] = t.source;
    j["source_status"] = source_status(t.source);
    if (!t.note.empty()) j["note"] = t.note;
    trains.push_back(j);
  }
  out["trains"] = trains;
  nlohmann::json missing = nlohmann::json::array();
  for (const UnavailableTrain& u : unavailable_trains()) missing.push_back({{"name", u.name}, {"reason", u.reason}});
  out["not_available"] = missing;
  // Multibody trains of the engine (MODEL.json "train"): axles and loads follow from their geometry and statics.
  nlohmann::json multibody = nlohmann::json::array();
  for (const std::string& name : viaduct::train_preset_names()) {
    const viaduct::TrainInput in = viaduct::train_preset(name);
    const viaduct::TrainModel t = viaduct::TrainModel::build(in);
    double load = 0.0;
    for (const auto& w : t.wheels()) load += w.static_load_N;
    multibody.push_back({{"name", name},
                         {"vehicles", in.vehicles.size()},
                         {"axles", t.wheels().size()},
                         {"length_m", t.length_m()},
                         {"total_load_kN", load / 1e3},
                         {"dofs", t.n_dofs()},
                         {"source", in.source},
                         {"source_status", source_status(in.source)}});
  }
  out["multibody_trains"] = multibody;
  out["hslm_b"] =
      "HSLM-B (EN 1991-2 Figure 6.13): N forces of 170 kN at spacing d; N and d must be given "
      "(the Figure 6.13 curves are not sourced)";
  return out;
}

// One row per train name (ICE2 is both an axle list and a multibody model: one row, both models).
void print_table(const nlohmann::json& lib) {
  std::map<std::string, const nlohmann::json*> multibody;
  for (const auto& t : lib["multibody_trains"]) multibody[t["name"].get<std::string>()] = &t;
  std::printf("%-10s %6s %10s %14s %-18s  %s\n", "name", "axles", "length_m", "total_load_kN", "models", "source (status)");
  auto row = [](const nlohmann::json& t, const std::string& models, const std::string& source) {
    std::printf("%-10s %6d %10.3f %14.1f %-18s  %s\n", t["name"].get<std::string>().c_str(), t["axles"].get<int>(),
                t["length_m"].get<double>(), t["total_load_kN"].get<double>(), models.c_str(), source.c_str());
  };
  auto with_status = [](const nlohmann::json& t) {
    return t["source"].get<std::string>() + " (" + t["source_status"].get<std::string>() + ")";
  };
  for (const auto& t : lib["trains"]) {
    const auto mb = multibody.find(t["name"].get<std::string>());
    if (mb == multibody.end()) {
      row(t, "axles", with_status(t));
      continue;
    }
    const nlohmann::json& m = *mb->second;
    row(t, "axles + multibody",
        "axles: " + with_status(t) + "; multibody (" + std::to_string(m["vehicles"].get<int>()) +
            " vehicles): " + with_status(m));
    multibody.erase(mb);
  }
  for (const auto& t : lib["multibody_trains"])
    if (multibody.count(t["name"].get<std::string>()))
      row(t, "multibody (" + std::to_string(t["vehicles"].get<int>()) + " veh.)", with_status(t));
  std::printf(
      "\nmodels: \"axles\" = moving forces and modal groups; \"multibody\" = interaction groups (axles from "
      "the vehicles' geometry)\n");
  std::printf("\nnot available as axle lists:\n");
  for (const auto& u : lib["not_available"])
    std::printf("  %-20s %s\n", u["name"].get<std::string>().c_str(), u["reason"].get<std::string>().c_str());
  std::printf("\n%s\n", lib["hslm_b"].get<std::string>().c_str());
}

}  // namespace

void add_trains_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("trains", "List the train library (HSLM and real trains) with sources");
  static bool as_json = false;
  cmd->add_flag("--json", as_json, "print the library as JSON");
  cmd->callback([] {
    viaduct::cli::run_guarded([] {
      const nlohmann::json lib = library_json();
      if (as_json) std::cout << lib.dump(2) << "\n";
      else print_table(lib);
      return 0;
    });
  });
}
