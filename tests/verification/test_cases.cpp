// Every verification case of `viaduct verify` as a test: the manual and the tests run the same code, so the
// published results cannot drift from it. Slow cases are tagged [slow] and left out of the default ctest run
// (run them with `build/tests/tests_verification "[slow]"`).
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "verification/suite.hpp"

using namespace viaduct::verification;

namespace {
std::set<std::string>& tested_ids() {
  static std::set<std::string> ids;
  return ids;
}

void check_case(const std::string& id) {
  const CaseResult r = run_case(find_case(id));
  INFO(id << (r.failure.empty() ? "" : ": " + r.failure));
  for (const Check& c : r.checks) {
    INFO(c.quantity << ": computed " << c.computed << ", expected " << c.expected << ", error " << c.error << ", tolerance "
                    << c.tolerance);
    CHECK(c.passed);
  }
  CHECK(r.passed);
  CHECK_FALSE(r.checks.empty());
  CHECK_FALSE(r.source.empty());
  CHECK_FALSE(r.reference.empty());
}
}  // namespace

#define VERIFICATION_CASE(id, tags)                           \
  TEST_CASE("Verification case " id, "[verification]" tags) { \
    tested_ids().insert(id);                                  \
    check_case(id);                                           \
  }

VERIFICATION_CASE("beam.simply_supported", "")
VERIFICATION_CASE("beam.fixed_fixed", "")
VERIFICATION_CASE("beam.continuous_two_span", "")
VERIFICATION_CASE("beam.elastic_supports", "")
VERIFICATION_CASE("moving_force.fryba_daf", "")
VERIFICATION_CASE("moving_force.cancellation", "")
VERIFICATION_CASE("moving_force.train_resonance", "")
VERIFICATION_CASE("interaction.sprung_mass", "")
VERIFICATION_CASE("vehicle.manchester_frequencies", "")
VERIFICATION_CASE("modal.vs_fe_bare_bridge", "")
VERIFICATION_CASE("modal.hslm_envelope_independent", "")
VERIFICATION_CASE("procedure.band_limit_keeps_n3", "")
VERIFICATION_CASE("procedure.modal_track_mass", "")
VERIFICATION_CASE("viaduct.three_decks_hslm", "[viaduct]")
VERIFICATION_CASE("viaduct.joint_rotation_and_step", "[viaduct]")
VERIFICATION_CASE("viaduct.reactions_and_shear", "[viaduct]")
VERIFICATION_CASE("viaduct.track_coupling", "[viaduct]")
VERIFICATION_CASE("torsion.frequencies", "[torsion]")
VERIFICATION_CASE("torsion.eccentric_moving_force", "[torsion]")
VERIFICATION_CASE("torsion.lm71_twist", "[torsion]")
VERIFICATION_CASE("torsion.double_track_resonance", "[torsion]")
VERIFICATION_CASE("torsion.double_track_modal", "[torsion][modal]")
VERIFICATION_CASE("lateral.frequencies", "[lateral]")
VERIFICATION_CASE("lateral.static", "[lateral]")
VERIFICATION_CASE("psd.band_variance", "")
VERIFICATION_CASE("psd.welch_spectrum", "")
VERIFICATION_CASE("seed.s3_ice2_resonance", "[seed]")
VERIFICATION_CASE("seed.s3_interaction_below_moving_forces", "[seed][slow]")
VERIFICATION_CASE("seed.s3_step_mesh_convergence", "[seed][slow]")
VERIFICATION_CASE("seed.s3_step_mesh_convergence_newmark", "[seed][slow]")
VERIFICATION_CASE("seed.s3_textbook_scheme", "[seed][slow]")
VERIFICATION_CASE("seed.s41_frequency_drop", "[seed]")
VERIFICATION_CASE("seed.s42_d1_contact_forces", "[seed][slow]")
VERIFICATION_CASE("seed.s42_d3_carbody", "[seed][slow]")
VERIFICATION_CASE("uncertainty.lognormal_damping", "[uncertainty]")
VERIFICATION_CASE("uncertainty.sobol_ishigami", "[uncertainty]")

TEST_CASE("Every case of the suite has its test above, and ids are unique", "[verification][suite]") {
  const std::set<std::string> listed = {"beam.simply_supported",
                                        "beam.fixed_fixed",
                                        "beam.continuous_two_span",
                                        "beam.elastic_supports",
                                        "moving_force.fryba_daf",
                                        "moving_force.cancellation",
                                        "moving_force.train_resonance",
                                        "interaction.sprung_mass",
                                        "vehicle.manchester_frequencies",
                                        "modal.vs_fe_bare_bridge",
                                        "modal.hslm_envelope_independent",
                                        "procedure.band_limit_keeps_n3",
                                        "procedure.modal_track_mass",
                                        "viaduct.three_decks_hslm",
                                        "viaduct.joint_rotation_and_step",
                                        "viaduct.reactions_and_shear",
                                        "viaduct.track_coupling",
                                        "torsion.frequencies",
                                        "torsion.eccentric_moving_force",
                                        "torsion.lm71_twist",
                                        "torsion.double_track_resonance",
                                        "torsion.double_track_modal",
                                        "lateral.frequencies",
                                        "lateral.static",
                                        "psd.band_variance",
                                        "psd.welch_spectrum",
                                        "seed.s3_ice2_resonance",
                                        "seed.s3_interaction_below_moving_forces",
                                        "seed.s3_step_mesh_convergence",
                                        "seed.s3_step_mesh_convergence_newmark",
                                        "seed.s3_textbook_scheme",
                                        "seed.s41_frequency_drop",
                                        "seed.s42_d1_contact_forces",
                                        "seed.s42_d3_carbody",
                                        "uncertainty.lognormal_damping",
                                        "uncertainty.sobol_ishigami"};
  std::set<std::string> ids;
  for (const auto& c : all_cases()) {
    CHECK(ids.insert(c.id).second);
    CHECK(listed.count(c.id) == 1);
    CHECK(static_cast<bool>(c.run));
  }
  CHECK(ids == listed);
}
