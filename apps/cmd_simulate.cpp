// viaduct simulate MODEL.json -o DIR: one passage; writes DIR/summary.json and DIR/history.csv.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "model_file/model_json.hpp"
#include "engine/simulate.hpp"
#include "input/json_input.hpp"
#include "output_files.hpp"
#include "input/output_safety.hpp"

namespace viaduct::cli {

void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Run one passage of MODEL.json; write DIR/summary.json and DIR/history.csv");
  static std::string model_path, out_dir;
  cmd->add_option("MODEL", model_path, "MODEL.json (docs/model-format.md)")->required();
  cmd->add_option("-o,--output", out_dir, "output folder")->required();
  cmd->callback([] {
    run_guarded([] {
      refuse_campaign_folder(out_dir);  // before the passage runs, not after
      const std::string base_dir = std::filesystem::path(model_path).parent_path().string();
      const nlohmann::json root = read_json_file(model_path);
      // A campaign given to simulate (issue 38: it said "/train: expected …"): named as such, exit 2.
      const bool campaign_schema = root.is_object() && root.contains("schema") && root["schema"].is_string() &&
                                   root["schema"].get<std::string>().rfind("viaduct-campaign/", 0) == 0;
      // Without a schema: a "trains" array of groups and no "train" (a MODEL.json may be a train library too).
      if (campaign_schema ||
          (root.is_object() && root.contains("trains") && root["trains"].is_array() && !root.contains("train")))
        throw InputError(campaign_schema ? "/schema" : "/trains",
                         "found a campaign (" +
                             std::string(campaign_schema ? "\"schema\": \"" + root["schema"].get<std::string>() + "\""
                                                         : "a \"trains\" array") +
                             "), expected a MODEL.json of one passage: this is a campaign, use viaduct run " + model_path +
                             " -o DIR");
      const PassageInput input = parse_model(root, base_dir);
      const StructureModel model = StructureModel::build(input.bridge, input.track);
      const PassageResult result = simulate_passage(model, input);
      write_passage_outputs(out_dir, model, result);
      std::cout << printable(passage_summary_json(model, result).dump(2), true) << "\n";  // names printable
      return exit_ok;
    });
  });
}

}  // namespace viaduct::cli
