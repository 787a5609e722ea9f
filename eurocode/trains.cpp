#include "eurocode/trains.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace viaduct::eurocode {
namespace {

constexpr double kN = 1e3;

// Figure 6.12 power-car and end-coach geometry [V2] (BeamDyn TL.hslmA; TrainLoad HSLMABuilder front half):
constexpr double power_car_wheelbase_m = 3.0;                                                     // 0 → 3 and 14 → 17
constexpr double power_car_inner_axles_m = 11.0;                                                  // 3 → 14
constexpr double power_car_to_end_coach_m = 3.525;                                                // 17 → 20.525
constexpr double power_car_length_axles_m = power_car_wheelbase_m * 2 + power_car_inner_axles_m;  // 17

std::string hslm_a_source() {
  return "EN 1991-2 §6.4.6.1.1, Figure 6.12 and Table 6.3 (N, D, d, P) [V2: BeamDyn trainloads.js, "
         "PyTTB HSLM_PARAMS]; axle layout per fact sheet §1.2";
}

}  // namespace

const std::vector<HslmAParameters>& hslm_a_table() {
  // EN 1991-2 Table 6.3 (EN 1991-2:2024 Table 8.4) [V2].
  static const std::vector<HslmAParameters> table = {
      {"HSLM-A1", 18, 18.0, 2.0, 170 * kN},  {"HSLM-A2", 17, 19.0, 3.5, 200 * kN}, {"HSLM-A3", 16, 20.0, 2.0, 180 * kN},
      {"HSLM-A4", 15, 21.0, 3.0, 190 * kN},  {"HSLM-A5", 14, 22.0, 2.0, 170 * kN}, {"HSLM-A6", 13, 23.0, 2.0, 180 * kN},
      {"HSLM-A7", 13, 24.0, 2.0, 190 * kN},  {"HSLM-A8", 12, 25.0, 2.5, 190 * kN}, {"HSLM-A9", 11, 26.0, 2.0, 210 * kN},
      {"HSLM-A10", 11, 27.0, 2.0, 210 * kN},
  };
  return table;
}

const HslmAParameters& hslm_a_parameters(int index) {
  if (index < 1 || index > 10) throw std::out_of_range("HSLM-A index " + std::to_string(index) + ": expected 1 … 10");
  return hslm_a_table()[static_cast<std::size_t>(index - 1)];
}

std::vector<Axle> hslm_a_axles(const HslmAParameters& p) {
  const int N = p.n_coaches;
  const double D = p.coach_length_m, d = p.bogie_axle_spacing_m, P = p.axle_load_N;
  if (N < 1) throw std::invalid_argument(p.name + ": N = " + std::to_string(N) + ": must be >= 1");
  if (!(D > 0) || !(d > 0) || !(P > 0)) throw std::invalid_argument(p.name + ": D, d and P must be > 0");
  const double c0 = power_car_length_axles_m + power_car_to_end_coach_m / 2;           // coupling point, 18.7625 m
  const double end_bogie_first = power_car_length_axles_m + power_car_to_end_coach_m;  // 20.525 m
  if (c0 + D - d / 2 <= end_bogie_first + d) throw std::invalid_argument(p.name + ": d too large for D (bogies overlap)");
  const double Lt = c0 + (N + 2) * D + power_car_to_end_coach_m / 2 + power_car_length_axles_m;

  std::vector<double> x = {0.0,
                           power_car_wheelbase_m,
                           power_car_wheelbase_m + power_car_inner_axles_m,
                           power_car_length_axles_m,
                           end_bogie_first,
                           end_bogie_first + d};
  for (int i = 1; i <= N + 1; ++i) {
    const double s = c0 + i * D;  // articulation (Jacobs) bogie centre
    x.push_back(s - d / 2);
    x.push_back(s + d / 2);
  }
  // Rear half: mirror image of the front half.
  for (double xf : {end_bogie_first + d, end_bogie_first, power_car_length_axles_m,
                    power_car_wheelbase_m + power_car_inner_axles_m, power_car_wheelbase_m, 0.0})
    x.push_back(Lt - xf);
  std::vector<Axle> axles;
  axles.reserve(x.size());
  for (double xi : x) axles.push_back({xi, P});
  return axles;
}

std::vector<Axle> hslm_a_axles(int index) { return hslm_a_axles(hslm_a_parameters(index)); }

std::vector<Axle> hslm_b_axles(int n_forces, double spacing_m) {
  if (n_forces < 1) throw std::invalid_argument("HSLM-B: N = " + std::to_string(n_forces) + ": must be >= 1");
  if (!(spacing_m > 0)) throw std::invalid_argument("HSLM-B: d must be > 0");
  std::vector<Axle> axles;
  for (int i = 0; i < n_forces; ++i) axles.push_back({i * spacing_m, hslm_b_axle_load_N});
  return axles;
}

HslmApplication hslm_application(StructureConfiguration configuration, double span_m) {
  if (!(span_m > 0)) throw std::invalid_argument("hslm_application: span must be > 0");
  HslmApplication a;
  // EN 1991-2 Table 6.4 [M]: simply supported L >= 7 m -> HSLM-A (A1…A10, or the critical train of
  // Annex E); L < 7 m -> HSLM-B; continuous or complex structures -> HSLM-A1 … A10.
  if (configuration == StructureConfiguration::continuous_or_complex) {
    a.use_hslm_a = true;
    a.reason = "continuous or complex structure: HSLM-A1 … A10";
  } else if (span_m >= 7.0) {
    a.use_hslm_a = true;
    a.reason = "simply supported span L >= 7 m: HSLM-A (A1 … A10, or the critical train of Annex E)";
  } else {
    a.use_hslm_b = true;
    a.reason =
        "simply supported span L < 7 m: HSLM-B (N and d from Figure 6.13, which is not sourced: "
        "supply them)";
  }
  return a;
}

const char* to_string(MultibodyModel m) {
  switch (m) {
    case MultibodyModel::none: return "no";
    case MultibodyModel::planned: return "planned";
    case MultibodyModel::available: return "yes";
  }
  return "?";
}

double train_length_m(const std::vector<Axle>& axles) {
  if (axles.empty()) return 0.0;
  double lo = axles.front().offset_m, hi = lo;
  for (const Axle& a : axles) lo = std::min(lo, a.offset_m), hi = std::max(hi, a.offset_m);
  return hi - lo;
}

double train_total_load_N(const std::vector<Axle>& axles) {
  double s = 0.0;
  for (const Axle& a : axles) s += a.load_N;
  return s;
}

TrainDefinition ice2() {
  // IAPF Annex C.2 via xcfem/xc python_modules/actions/railway_traffic/IAPF_rail_load_models.py [V]
  // (fact sheet §4.1): 2 power cars (4 axles @ 195 kN) + 12 coaches (4 axles @ 112 kN), 56 axles.
  TrainDefinition t;
  t.name = "ICE2";
  const double pc = 195 * kN, coach = 112 * kN;
  for (double x : {0.0, 3.00, 11.46, 14.46}) t.axles.push_back({x, pc});
  for (int j = 0; j < 12; ++j) {
    const double b = 19.31 + 26.40 * j;  // coach pitch 26.40 m; bogie spacing 2.5 m; bogie centres 19.0 m
    for (double x : {b, b + 2.50, b + 19.00, b + 21.50}) t.axles.push_back({x, coach});
  }
  for (double x : {336.06, 339.06, 347.52, 350.52}) t.axles.push_back({x, pc});
  t.source =
      "IAPF (Spanish railway-bridge actions) Annex C.2, as coded in xcfem/xc IAPF_rail_load_models.py "
      "[V]";
  t.multibody = MultibodyModel::available;  // engine preset "ICE2" (engine/vehicle_presets.cpp), same axles
  t.note = "multibody data (fact sheet §4.3) are [M?]: masses consistent with these loads, k and c unverified";
  return t;
}

TrainDefinition talgo_av() {
  // IAPF Annex C.2 via xcfem/xc IAPF_rail_load_models.py [V] (fact sheet §4.1), copied verbatim:
  // double unit, 40 axles @ 170 kN.
  TrainDefinition t;
  t.name = "TalgoAV";
  const double P = 170 * kN;
  auto add = [&](double x) { t.axles.push_back({x, P}); };
  auto rake = [&](double first, double second, double run_start, double last) {
    add(first);
    add(second);
    for (int k = 0; k <= 8; ++k) add(run_start + 13.14 * k);  // single axles every 13.14 m
    add(last);
  };
  for (double x : {0.0, 2.65, 11.00, 13.65}) add(x);
  rake(19.13, 28.10, 41.24, 155.33);
  for (double x : {160.80, 163.45, 171.80, 174.45}) add(x);
  for (double x : {181.60, 184.25, 192.60, 195.25}) add(x);
  rake(200.73, 209.70, 222.84, 336.93);
  for (double x : {342.40, 345.05, 353.40, 356.05}) add(x);
  t.source = "IAPF Annex C.2 (Talgo 350 / Talgo AV), as coded in xcfem/xc IAPF_rail_load_models.py [V]";
  return t;
}

std::vector<TrainDefinition> train_library() {
  std::vector<TrainDefinition> lib;
  for (int i = 1; i <= 10; ++i) {
    TrainDefinition t;
    t.name = hslm_a_parameters(i).name;
    t.axles = hslm_a_axles(i);
    t.source = hslm_a_source();
    lib.push_back(std::move(t));
  }
  lib.push_back(ice2());
  lib.push_back(talgo_av());
  return lib;
}

std::optional<TrainDefinition> find_train(const std::string& name) {
  for (TrainDefinition& t : train_library())
    if (t.name == name) return std::move(t);
  return std::nullopt;
}

std::vector<UnavailableTrain> unavailable_trains() {
  const std::string why =
      "no public axle-by-axle source found (ERRI D214 / EN 1991-2:2023 annex / TSI INF appendix not "
      "available; fact sheet §4.1 [NF]); memory-only geometry is not used";
  return {
      {"Eurostar", why}, {"Thalys/TGV", why}, {"ETR-Y (ETR 500 Y)", why}, {"Virgin (Class 390)", why}, {"ICE3 / AVE S103", why}};
}

}  // namespace viaduct::eurocode
