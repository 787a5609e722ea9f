// Vehicle and train presets. Values are those of the planar model (both sides of a vehicle combined).
// Facts and their verification status: ../shared/reference/eurocode-and-data.md §4 (TTB-2D TrainProp_*.m
// files, where a 3-D source's per-side stiffness and damping were doubled for the planar model).
#include <map>
#include <stdexcept>

#include "engine/vehicle.hpp"

namespace viaduct {

const char* to_string(VehicleRole r) {
  switch (r) {
    case VehicleRole::passenger: return "passenger";
    case VehicleRole::power_car: return "power_car";
    case VehicleRole::locomotive: return "locomotive";
    case VehicleRole::freight: return "freight";
  }
  return "?";
}

bool parse_vehicle_role(const std::string& s, VehicleRole& out) {
  for (VehicleRole r : {VehicleRole::passenger, VehicleRole::power_car, VehicleRole::locomotive, VehicleRole::freight})
    if (s == to_string(r)) {
      out = r;
      return true;
    }
  return false;
}

namespace {

VehicleInput bogie_car(const std::string& name, double body_m, double body_I, double bogie_dist, double front_oh, double rear_oh,
                       double bogie_m, double bogie_I, double wheelbase, double wheelset_m, double k1, double c1, double k2,
                       double c2, const std::string& source) {
  VehicleInput v;
  v.name = name;
  v.kind = VehicleInput::Kind::bogie_car;
  v.body_mass_kg = body_m;
  v.body_pitch_inertia_kgm2 = body_I;
  v.bogie_centre_distance_m = bogie_dist;
  v.front_overhang_m = front_oh;
  v.rear_overhang_m = rear_oh;
  v.bogie_mass_kg = bogie_m;
  v.bogie_pitch_inertia_kgm2 = bogie_I;
  v.wheelbase_m = wheelbase;
  v.wheelset_mass_kg = wheelset_m;
  v.primary_stiffness_N_per_m = k1;
  v.primary_damping_Ns_per_m = c1;
  v.secondary_stiffness_N_per_m = k2;
  v.secondary_damping_Ns_per_m = c2;
  v.source = source;
  return v;
}

const std::string ttb2d = " (values as in TTB-2D TrainProp files; per-side values doubled for the planar model)";

std::map<std::string, VehicleInput> make_vehicles() {
  std::map<std::string, VehicleInput> m;
  // Iwnicki (1998), "The Manchester benchmarks for rail vehicle simulation", Vehicle System Dynamics 30:295.
  m["manchester"] = bogie_car("manchester", 32000, 1.97e6, 19.0, 3.0, 3.0, 2615, 1476, 2.56, 1813, 2 * 1.2e6, 2 * 4e3, 2 * 430e3,
                              2 * 20e3, "Iwnicki 1998, VSD 30:295" + ttb2d);
  // ICE 2: Doménech, Museros & Martínez-Rodrigo (2014), Eng. Struct. 72:123, from ERRI D214. Masses agree
  // with the IAPF axle loads (195 kN power car, 112 kN coach); stiffness and damping UNVERIFIED (fact
  // sheet §4.3, from memory). Overhangs chosen so that the axle positions equal IAPF Annex C.2 exactly:
  // power car axles 0, 3, 11.46, 14.46 m; coach pitch 26.40 m.
  const std::string ice2 =
      "Doménech, Museros & Martínez-Rodrigo 2014, Eng Struct 72:123 (ERRI D214); masses consistent "
      "with IAPF axle loads; k and c unverified; overhangs fitted to IAPF Annex C.2 axle positions";
  m["ICE2_power_car"] =
      bogie_car("ICE2_power_car", 60768, 1.344e6, 11.46, 3.9, 3.9, 5600, 21840, 3.0, 2003, 4.80e6, 1.08e5, 1.76e6, 1.52e5, ice2);
  m["ICE2_coach"] =
      bogie_car("ICE2_coach", 33930, 2.115e6, 19.0, 3.7, 3.7, 2373, 1832, 2.5, 1728, 1.60e6, 2.0e4, 3.0e5, 6.0e3, ice2);
  // AVE S103 / ICE 3 (Velaro E): Goicolea (2014), oa.upm.es/43946. Gaps between cars: not given (0 here).
  const std::string ave = "Goicolea 2014, oa.upm.es/43946" + ttb2d + "; gaps between cars not given (0)";
  m["AVE_S103_end_car_front"] = bogie_car("AVE_S103_end_car_front", 47800, 1957888, 17.375, 4.76, 3.70, 3500, 1715, 2.5, 1800,
                                          2 * 1.2e6, 2 * 10e3, 2 * 350e3, 2 * 20e3, ave);
  m["AVE_S103_car"] = bogie_car("AVE_S103_car", 47800, 1957888, 17.375, 3.70, 3.70, 3500, 1715, 2.5, 1800, 2 * 1.2e6, 2 * 10e3,
                                2 * 350e3, 2 * 20e3, ave);
  m["AVE_S103_light_car"] = bogie_car("AVE_S103_light_car", 41200, 1687552, 17.375, 3.70, 3.70, 3500, 1372, 2.5, 1800, 2 * 1.2e6,
                                      2 * 10e3, 2 * 350e3, 2 * 20e3, ave);
  m["AVE_S103_end_car_rear"] = bogie_car("AVE_S103_end_car_rear", 47800, 1957888, 17.375, 3.70, 4.76, 3500, 1715, 2.5, 1800,
                                         2 * 1.2e6, 2 * 10e3, 2 * 350e3, 2 * 20e3, ave);
  // Eurostar: Doménech (2014) PhD, UPV, doi 10.4995/Thesis/10251/36740, as in TTB-2D. The secondary damping
  // of the articulated trailers is flagged "???" (0) in the source file. Which car owns each Jacobs bogie
  // (here: the car in front) is our assumption.
  const std::string es = "Doménech 2014 PhD (UPV), via TTB-2D; trailer secondary damping flagged uncertain in source";
  m["eurostar_power_car"] =
      bogie_car("eurostar_power_car", 51500, 1.05e6, 14.0, 6.275, 6.275, 2200, 1900, 3.0, 1700, 2.6e6, 12e3, 3.26e6, 90e3, es);
  m["ICE2_power_car"].role = VehicleRole::power_car;
  m["eurostar_power_car"].role = VehicleRole::power_car;
  m["eurostar_EC1"] =
      bogie_car("eurostar_EC1", 35860, 1.658e6, 18.7, 3.8, 0.0, 2200, 1900, 3.0, 1700, 2.6e6, 12e3, 90e3, 20e3, es);
  m["eurostar_EC1"].body_cg_from_front_bogie_m = 5.448;
  m["eurostar_EC2_8"] =
      bogie_car("eurostar_EC2_8", 22525, 0.81e6, 18.7, 0.0, 0.0, 2900, 2508, 3.0, 1900, 2.0e6, 12e3, 580e3, 0.0, es);
  m["eurostar_EC2_8"].front_bogie_shared = true;
  m["eurostar_EC2_8"].body_cg_from_front_bogie_m = 8.926;
  m["eurostar_EC9"] =
      bogie_car("eurostar_EC9", 27122, 1.254e6, 18.7, 0.0, 3.265, 2900, 2508, 3.0, 1900, 1.32e6, 12e3, 250e3, 20e3, es);
  m["eurostar_EC9"].front_bogie_shared = true;
  m["eurostar_EC9"].body_cg_from_front_bogie_m = 13.252;
  return m;
}

const std::map<std::string, VehicleInput>& vehicles() {
  static const auto m = make_vehicles();
  return m;
}

// The same car running backwards (for the rear half of a symmetric set).
VehicleInput reversed(VehicleInput v, bool front_shared) {
  std::swap(v.front_overhang_m, v.rear_overhang_m);
  if (v.body_cg_from_front_bogie_m >= 0) v.body_cg_from_front_bogie_m = v.bogie_centre_distance_m - v.body_cg_from_front_bogie_m;
  v.front_bogie_shared = front_shared;
  v.name += "_reversed";
  return v;
}

std::map<std::string, TrainInput> make_trains() {
  std::map<std::string, TrainInput> t;
  const auto& v = vehicles();
  {
    TrainInput ice2{"ICE2", "2 power cars + 12 coaches, as in the seed paper §3 (Cantero et al. 2016)", {}};
    ice2.vehicles.push_back(v.at("ICE2_power_car"));
    for (int i = 0; i < 12; ++i) ice2.vehicles.push_back(v.at("ICE2_coach"));
    ice2.vehicles.push_back(v.at("ICE2_power_car"));
    t["ICE2"] = ice2;
  }
  {
    TrainInput ave{"AVE_S103", "8 cars, Goicolea 2014", {}};
    ave.vehicles = {v.at("AVE_S103_end_car_front"), v.at("AVE_S103_car"), v.at("AVE_S103_car"), v.at("AVE_S103_light_car"),
                    v.at("AVE_S103_light_car"),     v.at("AVE_S103_car"), v.at("AVE_S103_car"), v.at("AVE_S103_end_car_rear")};
    t["AVE_S103"] = ave;
  }
  {
    TrainInput es{"Eurostar", "power car + 9 articulated trailers, mirrored: Doménech 2014 via TTB-2D", {}};
    es.vehicles.push_back(v.at("eurostar_power_car"));
    es.vehicles.push_back(v.at("eurostar_EC1"));
    for (int i = 0; i < 7; ++i) es.vehicles.push_back(v.at("eurostar_EC2_8"));
    es.vehicles.push_back(v.at("eurostar_EC9"));
    es.vehicles.push_back(reversed(v.at("eurostar_EC9"), false));
    for (int i = 0; i < 7; ++i) es.vehicles.push_back(reversed(v.at("eurostar_EC2_8"), true));
    es.vehicles.push_back(reversed(v.at("eurostar_EC1"), true));
    es.vehicles.push_back(v.at("eurostar_power_car"));
    t["Eurostar"] = es;
  }
  t["manchester"] = TrainInput{"manchester", "one Manchester benchmark coach (Iwnicki 1998)", {v.at("manchester")}};
  return t;
}

const std::map<std::string, TrainInput>& trains() {
  static const auto m = make_trains();
  return m;
}

template <class Map>
std::string known(const Map& m) {
  std::string s;
  for (const auto& [k, x] : m) s += (s.empty() ? "\"" : ", \"") + k + "\"";
  return s;
}

}  // namespace

std::vector<std::string> vehicle_preset_names() {
  std::vector<std::string> n;
  for (const auto& [k, x] : vehicles()) n.push_back(k);
  return n;
}

VehicleInput vehicle_preset(const std::string& name) {
  auto it = vehicles().find(name);
  if (it == vehicles().end())
    throw std::invalid_argument("unknown vehicle \"" + name + "\": expected one of " + known(vehicles()));
  return it->second;
}

std::vector<std::string> train_preset_names() {
  std::vector<std::string> n;
  for (const auto& [k, x] : trains()) n.push_back(k);
  return n;
}

TrainInput train_preset(const std::string& name) {
  auto it = trains().find(name);
  if (it == trains().end()) throw std::invalid_argument("unknown train \"" + name + "\": expected one of " + known(trains()));
  return it->second;
}

}  // namespace viaduct
