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

// MODEL.json's and campaigns' trains and vehicles (docs/trains.md): presets, library files, inline
// definitions, and their inline JSON back (parse_train / parse_vehicle read it to the same input).
namespace viaduct {

VehicleInput parse_vehicle(const nlohmann::json& j, const std::string& pointer, int* repeat) {
  *repeat = 1;
  auto preset = [&](const std::string& name, const std::string& ptr) {
    try {
      return vehicle_preset(name);
    } catch (const std::invalid_argument& e) {
      throw InputError(ptr, e.what());
    }
  };
  if (j.is_string()) return preset(j.get<std::string>(), pointer);
  const JsonObject o(j, pointer);
  VehicleInput v = o.has("preset") ? preset(o.string("preset"), o.pointer("preset")) : VehicleInput{};
  *repeat = o.integer_or("repeat", 1, 1);
  if (*repeat > static_cast<int>(max_train_vehicles))
    throw InputError(o.pointer("repeat"), "found " + std::to_string(*repeat) + ", expected at most " +
                                              std::to_string(max_train_vehicles) + " vehicles");
  v.name = o.string_or("name", v.name.empty() ? "vehicle" : v.name);
  if (v.name.size() > max_name_chars)
    throw InputError(o.pointer("name"), "found a name of " + std::to_string(v.name.size()) + " characters, expected at most " +
                                            std::to_string(max_name_chars));
  v.source = o.string_or("source", v.source);
  if (o.has("kind")) {
    const std::string k = o.string("kind");
    if (k == "bogie_car") v.kind = VehicleInput::Kind::bogie_car;
    else if (k == "sprung_mass") v.kind = VehicleInput::Kind::sprung_mass;
    else throw InputError(o.pointer("kind"), "found \"" + k + "\", expected \"bogie_car\" or \"sprung_mass\"");
  }
  if (o.has("role")) {
    const std::string r = o.string("role");
    if (!parse_vehicle_role(r, v.role))
      throw InputError(o.pointer("role"),
                       "found \"" + r + "\", expected \"passenger\", \"power_car\", \"locomotive\" or \"freight\"");
  }
  std::vector<std::string> allowed = {
      "preset", "repeat", "name", "source", "kind", "role", "axles_per_bogie", "front_bogie_shared"};
  o.read_numbers(
      {
          {"body_mass_kg", &v.body_mass_kg, NumberRule::positive, "kg"},
          {"body_pitch_inertia_kgm2", &v.body_pitch_inertia_kgm2, NumberRule::positive, "kg·m²"},
          {"body_cg_from_front_bogie_m", &v.body_cg_from_front_bogie_m, NumberRule::non_negative, "m"},
          {"bogie_mass_kg", &v.bogie_mass_kg, NumberRule::positive, "kg"},
          {"bogie_pitch_inertia_kgm2", &v.bogie_pitch_inertia_kgm2, NumberRule::positive, "kg·m²"},
          {"wheelset_mass_kg", &v.wheelset_mass_kg, NumberRule::positive, "kg"},
          {"primary_stiffness_N_per_m", &v.primary_stiffness_N_per_m, NumberRule::positive, "N/m per axle"},
          {"primary_damping_Ns_per_m", &v.primary_damping_Ns_per_m, NumberRule::non_negative, "N·s/m per axle"},
          {"secondary_stiffness_N_per_m", &v.secondary_stiffness_N_per_m, NumberRule::positive, "N/m per bogie"},
          {"secondary_damping_Ns_per_m", &v.secondary_damping_Ns_per_m, NumberRule::non_negative, "N·s/m per bogie"},
          {"bogie_centre_distance_m", &v.bogie_centre_distance_m, NumberRule::positive, "m"},
          {"wheelbase_m", &v.wheelbase_m, NumberRule::non_negative, "m"},
          {"front_overhang_m", &v.front_overhang_m, NumberRule::non_negative, "m"},
          {"rear_overhang_m", &v.rear_overhang_m, NumberRule::non_negative, "m"},
          {"gap_m", &v.gap_m, NumberRule::non_negative, "m"},
      },
      allowed);
  v.axles_per_bogie = o.integer_or("axles_per_bogie", v.axles_per_bogie, 1);
  if (v.axles_per_bogie > max_axles_per_bogie)
    throw InputError(o.pointer("axles_per_bogie"), "found " + std::to_string(v.axles_per_bogie) + ", expected at most " +
                                                       std::to_string(max_axles_per_bogie) + " axles per bogie");
  // Lengths beyond any vehicle (a 1e9 m bogie distance overflowed the step count, issue 18).
  for (auto [key, value] : {std::pair<const char*, double>{"bogie_centre_distance_m", v.bogie_centre_distance_m},
                            {"wheelbase_m", v.wheelbase_m},
                            {"front_overhang_m", v.front_overhang_m},
                            {"rear_overhang_m", v.rear_overhang_m},
                            {"gap_m", v.gap_m},
                            {"body_cg_from_front_bogie_m", v.body_cg_from_front_bogie_m}})
    if (value > 100.0)
      throw InputError(o.pointer(key), "found " + format_number(value) + " m, expected at most 100 m (one vehicle)");
  v.front_bogie_shared = o.boolean_or("front_bogie_shared", v.front_bogie_shared);
  o.reject_unknown_keys(allowed);
  return v;
}

TrainInput parse_train(const nlohmann::json& j, const std::string& pointer, const std::string& base_dir) {
  if (j.is_string()) {
    try {
      return train_preset(j.get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw InputError(pointer, e.what());
    }
  }
  const JsonObject o(j, pointer);
  if (o.has("library")) {
    // A library train that names a library (itself, say) would recurse until the stack overflows.
    // The error names the library as the user wrote it, at the user's pointer (the outermost call).
    struct LibraryChain : InputError {
      using InputError::InputError;
    };
    static thread_local int library_depth = 0;
    if (library_depth >= 4) throw LibraryChain(o.pointer("library"), "");
    struct DepthGuard {
      int& d;
      explicit DepthGuard(int& depth) : d(depth) { ++d; }
      ~DepthGuard() { --d; }
    } depth_guard(library_depth);
    const std::string file = resolve_model_path(base_dir, o.string("library"));
    const std::string name = o.string("name");
    o.reject_unknown_keys({"library", "name"});
    nlohmann::json lib;
    try {
      lib = read_json_file(file);
    } catch (const InputError& e) {
      // The file's own pointer, if any, stays in the message.
      throw InputError(o.pointer("library"), e.pointer().empty() ? std::string(e.what()).substr(2) : std::string(e.what()));
    }
    if (!lib.is_object() || !lib.contains("trains") || !lib["trains"].is_array())
      throw InputError(o.pointer("library"), "\"" + file + "\" must hold {\"trains\": [ … ]}");
    // Two trains of one name in a library ran the first silently (issue 38): refused.
    std::size_t n_named = 0;
    for (const auto& t : lib["trains"])
      n_named += t.is_object() && t.contains("name") && t["name"].is_string() && t["name"].get<std::string>() == name;
    if (n_named > 1)
      throw InputError(o.pointer("name"), "found " + std::to_string(n_named) + " trains named \"" + name + "\" in \"" + file +
                                              "\", expected one: a library's train names are unique");
    for (std::size_t k = 0; k < lib["trains"].size(); ++k) {
      const auto& t = lib["trains"][k];
      if (t.is_object() && t.value("name", "") == name) {
        try {
          return parse_train(t, file + "#/trains/" + std::to_string(k), base_dir);
        } catch (const LibraryChain&) {
          if (library_depth > 1) throw;
          throw InputError(o.pointer("library"),
                           "found \"" + o.string("library") +
                               "\" naming train libraries more than 4 deep (a loop?), expected a train inside the library");
        }
      }
    }
    throw InputError(o.pointer("name"), "no train \"" + name + "\" in \"" + file + "\"");
  }
  TrainInput t;
  t.name = o.string_or("name", "train");
  t.source = o.string_or("source", "");
  const auto& vehicles = o.at("vehicles");
  if (!vehicles.is_array() || vehicles.empty())
    throw InputError(o.pointer("vehicles"), "found " + describe_json(vehicles) + ", expected a non-empty array of vehicles");
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    int repeat = 1;
    const VehicleInput v = parse_vehicle(vehicles[k], json_pointer_append(o.pointer("vehicles"), k), &repeat);
    if (t.vehicles.size() + static_cast<std::size_t>(repeat) > max_train_vehicles)
      throw InputError(json_pointer_append(o.pointer("vehicles"), k),
                       "found a train of more than " + std::to_string(max_train_vehicles) + " vehicles, expected at most " +
                           std::to_string(max_train_vehicles));
    for (int r = 0; r < repeat; ++r) t.vehicles.push_back(v);
    // Two bogies per vehicle at most: the axles the passage will carry, and the train's length, end to end
    // (engine/model_checks.hpp).
    std::size_t n_axles = 0;
    double length_m = 0.0;
    for (const VehicleInput& w : t.vehicles) {
      n_axles += 2 * static_cast<std::size_t>(w.axles_per_bogie);
      length_m += w.gap_m + w.front_overhang_m + w.bogie_centre_distance_m + w.rear_overhang_m;
    }
    if (n_axles > max_train_axles)
      throw InputError(json_pointer_append(o.pointer("vehicles"), k),
                       "found a train of up to " + std::to_string(n_axles) + " axles, expected at most " +
                           std::to_string(max_train_axles) + " (a real train has up to about 200)");
    if (length_m > max_train_length_m)
      throw InputError(json_pointer_append(o.pointer("vehicles"), k), "found a train of " + format_number(length_m, 4) +
                                                                          " m, expected a train at most " +
                                                                          format_number(max_train_length_m) + " m long");
  }
  o.reject_unknown_keys({"name", "source", "vehicles"});
  return t;
}

nlohmann::json vehicle_json(const VehicleInput& v) {
  nlohmann::json j = {{"name", v.name},
                      {"source", v.source},
                      {"kind", v.kind == VehicleInput::Kind::sprung_mass ? "sprung_mass" : "bogie_car"},
                      {"role", to_string(v.role)},
                      {"axles_per_bogie", v.axles_per_bogie},
                      {"front_bogie_shared", v.front_bogie_shared}};
  // Zero means "not given" for the masses and stiffnesses parse_vehicle requires positive (a sprung mass
  // has no bogie): written only when set, so that the JSON reads back.
  const std::pair<const char*, double> numbers[] = {{"body_mass_kg", v.body_mass_kg},
                                                    {"body_pitch_inertia_kgm2", v.body_pitch_inertia_kgm2},
                                                    {"bogie_mass_kg", v.bogie_mass_kg},
                                                    {"bogie_pitch_inertia_kgm2", v.bogie_pitch_inertia_kgm2},
                                                    {"wheelset_mass_kg", v.wheelset_mass_kg},
                                                    {"primary_stiffness_N_per_m", v.primary_stiffness_N_per_m},
                                                    {"primary_damping_Ns_per_m", v.primary_damping_Ns_per_m},
                                                    {"secondary_stiffness_N_per_m", v.secondary_stiffness_N_per_m},
                                                    {"secondary_damping_Ns_per_m", v.secondary_damping_Ns_per_m},
                                                    {"bogie_centre_distance_m", v.bogie_centre_distance_m},
                                                    {"wheelbase_m", v.wheelbase_m},
                                                    {"front_overhang_m", v.front_overhang_m},
                                                    {"rear_overhang_m", v.rear_overhang_m},
                                                    {"gap_m", v.gap_m}};
  for (const auto& [key, value] : numbers)
    if (value != 0.0) j[key] = value;
  if (v.body_cg_from_front_bogie_m >= 0.0) j["body_cg_from_front_bogie_m"] = v.body_cg_from_front_bogie_m;
  return j;
}

nlohmann::json train_json(const TrainInput& t) {
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehicleInput& v : t.vehicles) vehicles.push_back(vehicle_json(v));
  return {{"name", t.name}, {"source", t.source}, {"vehicles", vehicles}};
}

}  // namespace viaduct
