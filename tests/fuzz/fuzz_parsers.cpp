// libFuzzer target: the irregularity CSV reader, the strict JSON reader, the MODEL.json parser, the
// profile SPEC parser (with the synthesis plan it asks for, when small) and the campaign parser (its checks
// section included) on arbitrary bytes. Bad input must end in viaduct::InputError (exit 2 with a JSON pointer); any other exception,
// a crash, a hang or a sanitizer report is a finding. A parsed campaign must also re-parse from its
// normalised form to the same hash (docs/campaign.md), and count its cases.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "psd/profile_spec.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::exception& e) {
  std::fprintf(stderr, "fuzz finding: %s: %s\n", what, e.what());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The irregularity CSV reader on the same bytes (seeded with the corpora's CSV files).
  try {
    const viaduct::IrregularityCsv csv = viaduct::parse_irregularity_csv(text, "fuzz.csv", "/irregularity/csv");
    if (!(csv.dx_m > 0 && std::isfinite(csv.dx_m) && std::isfinite(csv.x0_m))) {
      std::fprintf(stderr, "fuzz finding: the CSV reader accepted a grid x0 = %g, dx = %g\n", csv.x0_m, csv.dx_m);
      std::abort();
    }
  } catch (const viaduct::InputError&) {
  } catch (const std::exception& e) {
    finding("irregularity CSV reader", e);
  }
  nlohmann::json root;
  try {
    root = viaduct::parse_json_text(text);
  } catch (const viaduct::InputError&) {
    return 0;
  } catch (const std::exception& e) {
    finding("JSON reader", e);
  }
  try {
    (void)viaduct::parse_model(root);
  } catch (const viaduct::InputError&) {
  } catch (const std::exception& e) {
    finding("MODEL.json parser", e);
  }
  // The SPEC of `viaduct profile`: InputError or the library's InvalidInput are its input errors.
  try {
    const viaduct::psd::ProfileSpec spec = viaduct::psd::parse_profile_spec(root);
    const auto& o = spec.options;
    double longest = 0.0;
    for (const auto& b : o.bands) longest = std::max(longest, b.lambda_max_m);
    // Plan only what a fuzzing run can hold (the plan itself refuses more than 2^25 samples).
    if ((o.length_m + 2.0 * longest + o.period_m) / o.dx_m < 65536.0) (void)viaduct::psd::make_plan(o);
  } catch (const viaduct::InputError&) {
  } catch (const viaduct::psd::InvalidInput&) {
  } catch (const std::exception& e) {
    finding("profile SPEC parser", e);
  }
  // At most 4 uncertain samples: each run is a campaign parse of its own (about 15 ms, far more under the
  // sanitizers), and a mutated "samples" of 19 999 would spend the whole fuzzing time and memory in one
  // input. The run-count cap itself is tested in tests/campaigns/test_uncertain.cpp.
  if (root.is_object() && root.contains("uncertain") && root["uncertain"].is_object()) {
    nlohmann::json& u = root["uncertain"];
    if (u.contains("samples") && u["samples"].is_number_integer() && u["samples"].get<long long>() > 4) u["samples"] = 4;
    if (u.contains("adaptive") && u["adaptive"].is_object())
      for (const char* k : {"max_samples", "initial_samples"})
        if (u["adaptive"].contains(k) && u["adaptive"][k].is_number_integer() && u["adaptive"][k].get<long long>() > 4)
          u["adaptive"][k] = 4;
  }
  try {
    const viaduct::campaigns::Campaign c = viaduct::campaigns::parse_campaign(root);
    (void)viaduct::campaigns::count_cases(c);
    const viaduct::campaigns::Campaign again = viaduct::campaigns::parse_campaign(c.normalised);
    if (again.hash != c.hash) {
      std::fprintf(stderr, "fuzz finding: the normalised campaign re-parses to another hash\n");
      std::abort();
    }
  } catch (const viaduct::InputError&) {
  } catch (const std::exception& e) {
    finding("campaign parser", e);
  }
  return 0;
}
