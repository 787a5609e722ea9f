#pragma once
// The profile SPEC of `viaduct profile` (format in docs/psd.md): one JSON object naming the PSD, the
// length and step, the bands or wavelength range, the σ target, the seed and realisation, the defects.
// Parsed here, beside the library it configures, so that the command and the fuzzer share one parser
// (issue 18), its parts by the parsers a campaign's /irregularities uses too (psd/irregularity_input.hpp,
// issue 21). The text itself comes through the strict JSON reader (input/json_file.hpp).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "input/json_input.hpp"
#include "psd/defects.hpp"
#include "psd/errors.hpp"
#include "psd/realisation.hpp"

namespace viaduct::psd {

struct ProfileSpec {
  ProfileOptions options;
  std::uint64_t seed = 0;
  std::uint64_t realisation = 0;
  std::vector<Defect> defects;
  bool target_from_quality = false;
};

// Every key checked (unknown keys, types, ranges, the combinations that exclude each other); InputError
// names the JSON pointer, the value found and what was expected.
ProfileSpec parse_profile_spec(const nlohmann::json& spec);

// A library InvalidInput raised while planning or realising `s` (its field is the SPEC's key path),
// rethrown as an InputError at its JSON pointer with the value found in `spec`.
[[noreturn]] void rethrow_spec_error(const InvalidInput& e, const nlohmann::json& spec, const ProfileSpec& s);

}  // namespace viaduct::psd
