// viaduct: railway-bridge dynamics under high-speed trains (see README.md).
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"viaduct " VIADUCT_VERSION ": train-track-bridge dynamics and EN 1991-2 dynamic checks"};
  app.set_version_flag("--version", std::string("viaduct ") + VIADUCT_VERSION);
  app.require_subcommand(1);
  for (int i = 0; i < argc; ++i) viaduct::cli::invoked_command() += (i ? " " : "") + std::string(argv[i]);
  viaduct::cli::add_simulate_command(app);
  viaduct::cli::add_modes_command(app);
  viaduct::cli::add_demo_command(app);
#ifdef VIADUCT_HAS_PROFILE
  add_profile_command(app);
#endif
#ifdef VIADUCT_HAS_TRAINS
  add_trains_command(app);
#endif
#ifdef VIADUCT_HAS_RUN
  void add_run_command(CLI::App&);  // apps/cmd_run.cpp (campaigns)
  void add_validate_command(CLI::App&);
  add_run_command(app);
  add_validate_command(app);
  void add_merge_command(CLI::App&);  // apps/cmd_merge.cpp (shards of a campaign)
  add_merge_command(app);
#endif
#ifdef VIADUCT_HAS_PLAN
  void add_plan_command(CLI::App&);  // apps/cmd_plan.cpp (campaigns)
  add_plan_command(app);
#endif
#ifdef VIADUCT_HAS_REPORT
  void add_report_command(CLI::App&);  // apps/cmd_report.cpp (reports)
  add_report_command(app);
#endif
#ifdef VIADUCT_HAS_RUN
  void add_init_command(CLI::App&);  // apps/cmd_init.cpp (a starter campaign)
  add_init_command(app);
#endif
  void add_verify_command(CLI::App&);  // apps/cmd_verify.cpp (verification)
  add_verify_command(app);
  // A first word that is no command is named as such (CLI11 would say "A subcommand is required").
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "viaduct: unknown command \"" << argv[1] << "\", expected one of: " << names << " (viaduct --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Usage errors exit 2 (the campaign issue's exit-status contract: 2 = bad input or usage).
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return viaduct::cli::command_exit_status();
}
