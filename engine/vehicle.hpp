#pragma once
// Planar multibody vehicles (seed §2.1, Figure 1): lumped masses, rigid bars, springs and dashpots,
// linearised for small rotations. One description covers the conventional 10-DOF bogie car, articulated
// sets whose car bodies share Jacobs bogies (TGV, Eurostar, HSLM-A's layout), locomotives with other axle
// counts per bogie, and the single sprung mass of the classical benchmarks. Documented in docs/trains.md.

#include <string>
#include <vector>

namespace viaduct {

// What a vehicle carries: passenger comfort (EN 1990 A2.4.4.3, b_v "in the coaches") is checked on
// passenger vehicles only. Default passenger: a vehicle not said to be otherwise is checked.
enum class VehicleRole { passenger, power_car, locomotive, freight };
const char* to_string(VehicleRole r);
// "passenger", "power_car", "locomotive", "freight"; false for anything else.
bool parse_vehicle_role(const std::string& s, VehicleRole& out);

struct VehicleInput {
  enum class Kind { bogie_car, sprung_mass };
  std::string name;
  Kind kind = Kind::bogie_car;
  VehicleRole role = VehicleRole::passenger;
  std::string source;  // where the values come from, with their uncertainty

  // Car body. pitch inertia about its centre of mass; the centre of mass lies body_cg_from_front_bogie_m
  // behind the front bogie centre (default: midway between the bogie centres).
  double body_mass_kg = 0.0;
  double body_pitch_inertia_kgm2 = 0.0;
  double body_cg_from_front_bogie_m = -1.0;  // < 0: midway

  // Bogies (bogie_car only) and wheelsets.
  double bogie_mass_kg = 0.0;
  double bogie_pitch_inertia_kgm2 = 0.0;
  double wheelset_mass_kg = 0.0;
  int axles_per_bogie = 2;  // 1 (a single axle "bogie"), 2, 3 …

  // Suspensions, both sides of the vehicle combined (the planar model): primary per axle, secondary per bogie.
  double primary_stiffness_N_per_m = 0.0;
  double primary_damping_Ns_per_m = 0.0;
  double secondary_stiffness_N_per_m = 0.0;
  double secondary_damping_Ns_per_m = 0.0;

  // Geometry along the train (s grows backwards from the front).
  double bogie_centre_distance_m = 0.0;
  double wheelbase_m = 0.0;       // first to last axle of one bogie
  double front_overhang_m = 0.0;  // body front end to front bogie centre
  double rear_overhang_m = 0.0;   // rear bogie centre to body rear end
  double gap_m = 0.0;             // from the previous vehicle's rear end to this one's front end
  // Articulated: the body's front rests on the previous vehicle's rear bogie (a Jacobs bogie shared by
  // both bodies); this vehicle then has only its own rear bogie. front_overhang_m and gap_m are unused.
  bool front_bogie_shared = false;
};

struct TrainInput {
  std::string name;
  std::string source;
  std::vector<VehicleInput> vehicles;
};

// Preset vehicles and trains, each with its source (see docs/trains.md):
// "manchester" (Iwnicki 1998 benchmark coach), "ICE2_power_car", "ICE2_coach", "AVE_S103_coach" (ICE 3
// family, end and intermediate variants as separate names), "eurostar_power_car", "eurostar_EC1", ….
// Trains: "ICE2" (2 power cars + 12 coaches, seed §3), "AVE_S103", "Eurostar", "manchester".
std::vector<std::string> vehicle_preset_names();
VehicleInput vehicle_preset(const std::string& name);
std::vector<std::string> train_preset_names();
TrainInput train_preset(const std::string& name);

}  // namespace viaduct
