// viaduct demo [-o DIR] [--threads N]: the main job on the embedded default campaign
// (examples/smoke.json: the seed paper's 36 m Skidträsk bridge under the HSLM-A1…A10 modal envelope, and
// ICE 2 as multibody vehicles with D1 irregularities), through the same pipeline as `viaduct run`.
#include "commands.hpp"
#include "campaigns/run/runner.hpp"
#include "output_files.hpp"

namespace viaduct::cli {
namespace {
const char* const default_campaign_json =
#include "demo_campaign.inc"
    ;
const char* const default_limits_json =
#include "demo_limits.inc"
    ;

// The embedded campaign with its limits file inlined (inline keys win, as in parse_limits): the same
// normalised campaign, and so the same hash, as `viaduct run examples/smoke.json`.
nlohmann::json default_campaign() {
  nlohmann::json c = nlohmann::json::parse(default_campaign_json);
  if (c.contains("limits") && c["limits"].contains("file")) {
    nlohmann::json merged = nlohmann::json::parse(default_limits_json);
    for (auto it = c["limits"].begin(); it != c["limits"].end(); ++it)
      if (it.key() != "file") merged[it.key()] = it.value();
    c["limits"] = merged;
  }
  return c;
}
}  // namespace

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the embedded default campaign (examples/smoke.json) end to end");
  static std::string out_dir = "viaduct-demo";
  static int threads = 0;
  cmd->add_option("-o,--output", out_dir, "output folder")->capture_default_str();
  cmd->add_option("--threads", threads, "OpenMP threads (0: all cores)")->check(viaduct::cli::thread_range(0));
  cmd->callback([] {
    run_guarded([] {
      campaigns::RunOptions options;
      options.output_dir = out_dir;
      options.threads = threads;
      options.resume = true;  // running the demo twice continues (or re-exports) instead of refusing
      const int status = campaigns::run_campaign_cli(default_campaign(), options);
      return finish_with_report(out_dir, status, false);
    });
  });
}

}  // namespace viaduct::cli
