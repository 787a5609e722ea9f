#pragma once
// Train load models of EN 1991-2 for dynamic analysis, as axle sequences (engine::Axle: offset behind the
// leading axle, downward load in N):
//   * HSLM-A1 … A10 (EN 1991-2 §6.4.6.1.1, Figure 6.12, Table 6.3 / Annex E Table E.1),
//   * HSLM-B (Figure 6.13) from explicit N and d,
//   * the Table 6.4 rule of which HSLM applies,
//   * a library of real trains with their sources.
// Geometry and values: ../shared/reference/eurocode-and-data.md §1 and §4 (tags [V2], [V], [M], [M?]).

#include <optional>
#include <string>
#include <vector>

#include "engine/model_input.hpp"

namespace viaduct::eurocode {

// One row of EN 1991-2 Table 6.3 (HSLM-A). [V2]: BeamDyn trainloads.js and PyTTB HSLM_PARAMS agree.
struct HslmAParameters {
  std::string name;                   // "HSLM-A1" …
  int n_coaches = 0;                  // N, number of intermediate coaches
  double coach_length_m = 0.0;        // D
  double bogie_axle_spacing_m = 0.0;  // d
  double axle_load_N = 0.0;           // P (every axle, power cars included)
};

// The ten rows A1 … A10 of Table 6.3, in order.
const std::vector<HslmAParameters>& hslm_a_table();
// Row of HSLM-A<index>, index 1 … 10; std::out_of_range otherwise.
const HslmAParameters& hslm_a_parameters(int index);

// The HSLM-A axle sequence of Figure 6.12 for (N, D, d, P): power car | end coach | N intermediate coaches
// | end coach | power car, articulated, rear half the mirror image of the front half; 2N + 14 axles, all P.
// Power car axles 0, 3, 14, 17 m; 3.525 m to the end coach; Jacobs bogies at 18.7625 + i·D ∓ d/2.
// Throws std::invalid_argument for N < 1 or D, d, P not > 0, or d too large for the coach.
std::vector<Axle> hslm_a_axles(const HslmAParameters& p);
std::vector<Axle> hslm_a_axles(int index);

// HSLM-B (Figure 6.13): N point forces of 170 kN [V: TrainLoad HSLMBBuilder] at uniform spacing d.
// The N(L) and d(L) curves of Figure 6.13 could not be sourced ([NF] in the fact sheet), so the caller
// must supply N and d read from the figure; nothing is defaulted. Throws std::invalid_argument for N < 1
// or d not > 0.
std::vector<Axle> hslm_b_axles(int n_forces, double spacing_m);
constexpr double hslm_b_axle_load_N = 170e3;  // EN 1991-2 Figure 6.13 [V]

// EN 1991-2 Table 6.4 [M]: which HSLM to use for a structure.
enum class StructureConfiguration { simply_supported, continuous_or_complex };
struct HslmApplication {
  bool use_hslm_a = false;  // all of A1 … A10 (or the critical one of Annex E for simple spans)
  bool use_hslm_b = false;
  std::string reason;
  std::string clause = "EN 1991-2 Table 6.4 (unverified: from memory in the fact sheet [M])";
};
HslmApplication hslm_application(StructureConfiguration configuration, double span_m);

// A real or universal train in the library.
enum class MultibodyModel { none, planned, available };
const char* to_string(MultibodyModel m);

struct TrainDefinition {
  std::string name;
  std::vector<Axle> axles;  // leading axle first, offset 0
  std::string source;
  MultibodyModel multibody = MultibodyModel::none;
  std::string note;
};

double train_length_m(const std::vector<Axle>& axles);      // first → last axle
double train_total_load_N(const std::vector<Axle>& axles);  // Σ axle loads

// Real trains with a public axle-by-axle source (fact sheet §4.1 [V], xcfem/xc IAPF_rail_load_models.py).
TrainDefinition ice2();
TrainDefinition talgo_av();

// The whole library: HSLM-A1 … A10 then the real trains, in a fixed order.
std::vector<TrainDefinition> train_library();
// A train by name (case-sensitive, as listed); nullopt when absent.
std::optional<TrainDefinition> find_train(const std::string& name);

// Trains the issue asks for that have no public axle list we could cite: name and reason.
struct UnavailableTrain {
  std::string name;
  std::string reason;
};
std::vector<UnavailableTrain> unavailable_trains();

}  // namespace viaduct::eurocode
