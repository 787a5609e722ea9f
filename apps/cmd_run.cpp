// `viaduct run CAMPAIGN.json -o DIR [--threads N] [--block K] [--resume [--repair]] [--force] [--junit FILE] [--shard i/N]` and
// `viaduct validate FILE`: the campaign pipeline of campaigns/run/runner.hpp (docs/campaign.md).
// Exit status: 0 all checks pass, 1 a check fails or is unresolved, 2 bad input or usage, 3 the run failed.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "campaigns/procedure/summarise.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/file/parallel.hpp"
#include "campaigns/run/line.hpp"
#include "campaigns/run/mpi_runner.hpp"
#include "campaigns/run/runner.hpp"
#include "campaigns/run/shard.hpp"
#include "commands.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"
#include "model_file/model_json.hpp"

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Run a campaign (docs/campaign.md): every case, aggregated and checked");
  static std::string file;
  static viaduct::campaigns::RunOptions opt;
  cmd->add_option("campaign", file, "CAMPAIGN.json")->required();
  cmd->add_option("-o,--output", opt.output_dir, "output folder (results.sqlite, cases.csv, summary.json)")->required();
  cmd->add_option("--threads", opt.threads, "OpenMP threads (default: all)")->check(viaduct::cli::thread_range(1));
  cmd->add_option("--block", opt.block,
                  "interaction cases of one train and speed solved together, K at a time (default " +
                      std::to_string(viaduct::campaigns::default_block_size) +
                      ", halved until there are two blocks per thread; 1: one case at a time; results are the same)")
      ->check(CLI::Range(1, 16));
  cmd->add_flag("--resume", opt.resume, "continue a stopped run of the same campaign in the folder");
  cmd->add_flag("--repair", opt.repair,
                "with --resume: rebuild a damaged results.sqlite from its sound cases (the damaged file is kept) and "
                "run the others again");
  cmd->add_flag("--force", opt.force, "run even if the campaign expands to more than max_cases cases");
  cmd->add_option("--junit", opt.junit_path, "also write the checks as JUnit XML");
  cmd->add_flag("-q,--quiet", opt.quiet, "no progress and no summary");
  static bool no_report = false;
  cmd->add_flag("--no-report", no_report,
                "do not write DIR/report.html and report.pdf at the end (a line: nor line_report.html/.pdf)");
  static std::string shard;
  cmd->add_option("--shard", shard, "run only shard i of N (1-based, e.g. 2/4); combine with `viaduct merge`");
  cmd->callback([] {
    viaduct::cli::run_guarded([] {
      // --threads for every parallel part of the command: the case loop and post-run take it as an
      // argument, the parse and prepare (campaigns/file/parallel.hpp) this, which would otherwise be every
      // core — several runs on one node would oversubscribe it (an MPI rank sets its share, mpi_runner.cpp).
      if (opt.threads > 0) viaduct::campaigns::parallel_threads() = opt.threads;
      const nlohmann::json root = viaduct::read_json_file(file);
      opt.base_dir = std::filesystem::path(file).parent_path().string();
      // Scale-out (docs/cluster.md): a shard, or one rank of an MPI job, or the whole run here.
      namespace vc = viaduct::campaigns;
      // A line (docs/campaign.md, "A whole line"): each bridge run as alone, with its report.
      if (vc::is_line_campaign(root)) {
        if (!shard.empty()) {
          if (vc::launched_by_mpi() && vc::launcher_world_size() > 1)
            throw viaduct::InputError("--shard", "found --shard " + shard +
                                                     " under mpirun, expected one of them: an MPI run spreads the "
                                                     "whole line's bridges over its ranks");
          return vc::run_line_shard_cli(root, opt, vc::parse_shard(shard));  // no report: a shard is no line
        }
        const auto after_bridge = [](const std::string& dir, int s) {
          return no_report ? s : viaduct::cli::finish_with_report(dir, s, opt.quiet);
        };
        // Under mpirun: one MPI lifetime for the whole line, whole bridges handed out to the ranks longest first.
        bool root_rank = true;
        const int status = vc::launched_by_mpi() ? vc::run_line_mpi(root, opt, after_bridge, root_rank)
                                                 : vc::run_line_cli(root, opt, after_bridge);
        if (!root_rank) return status;
        return no_report ? status : viaduct::cli::finish_with_report(opt.output_dir, status, opt.quiet, true);
      }
      if (!shard.empty()) {
        const vc::ShardSpec spec = vc::parse_shard(shard);
        if (vc::launched_by_mpi() && vc::launcher_world_size() > 1)
          throw viaduct::InputError("--shard", "found --shard " + shard +
                                                   " under mpirun, expected one of them: an MPI run "
                                                   "spreads the whole campaign over its ranks");
        return vc::run_shard_cli(root, opt, spec);  // no report: a shard is not a campaign
      }
      bool root_rank = true;
      const int status =
          vc::launched_by_mpi() ? vc::run_campaign_mpi(root, opt, root_rank) : vc::run_whole_campaign_cli(root, opt);
      if (!root_rank) return status;
      return no_report ? status : viaduct::cli::finish_with_report(opt.output_dir, status, opt.quiet);
    });
  });
}

void add_validate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("validate", "Check a campaign file against docs/campaign.schema.json's rules");
  static std::string file;
  cmd->add_option("file", file, "CAMPAIGN.json")->required();
  cmd->callback([] {
    viaduct::cli::run_guarded([] {
      namespace vc = viaduct::campaigns;
      const nlohmann::json root = viaduct::read_json_file(file);
      if (vc::is_line_campaign(root)) {  // every bridge's campaign, as `viaduct run` validates them before the first
        vc::RunOptions o;
        o.base_dir = std::filesystem::path(file).parent_path().string();
        o.force = true;  // as for one campaign: more cases than max_cases is a note here, a refusal of `run`
        const std::vector<vc::LineBridge> bridges = vc::line_bridges(root, o.base_dir);
        vc::validate_line(bridges, o);
        std::printf("%s: valid line of %zu bridges (%s)\n", file.c_str(), bridges.size(), viaduct::campaigns::campaign_schema);
        for (const vc::LineBridge& b : bridges) {
          const vc::Campaign c = vc::parse_campaign(b.campaign, o.base_dir);
          std::printf("  %s (km %s): %zu cases, hash %s\n", b.name.c_str(), viaduct::format_number(b.chainage_km).c_str(),
                      vc::count_cases(c), c.hash.c_str());
          if (vc::count_cases(c) > static_cast<std::size_t>(c.max_cases))
            std::printf("    note: more cases than max_cases (%d): `viaduct run` needs --force\n", c.max_cases);
          for (const std::string& why : vc::checks_it_cannot_make(c))
            std::printf("    cannot pass: %s\n", viaduct::printable(why).c_str());
        }
        return 0;
      }
      const viaduct::campaigns::Campaign c = viaduct::campaigns::read_campaign_file(file);
      // Also what only the built models can tell (vehicle/wheel indices, the irregularity grid).
      (void)viaduct::campaigns::prepare(c);
      const std::size_t n = viaduct::campaigns::count_cases(c);
      std::printf("%s: valid %s, %zu cases (max_cases %d), hash %s\n", file.c_str(), viaduct::campaigns::campaign_schema, n,
                  c.max_cases, c.hash.c_str());
      if (n > static_cast<std::size_t>(c.max_cases))
        std::printf("  note: more cases than max_cases: `viaduct run` needs --force\n");
      // Valid is not passable: what the run will report as not made (issue 38), said before it runs.
      for (const std::string& why : viaduct::campaigns::checks_it_cannot_make(c))
        std::printf("  cannot pass: %s\n", viaduct::printable(why).c_str());
      return 0;
    });
  });
}
