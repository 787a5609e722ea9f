// `viaduct verify [-o DIR] [--full] [--only ID]... [--no-pdf] [--markdown FILE]`: runs the verification
// suite (verification/suite.hpp) and writes DIR/verification.json, .html and .pdf (docs/verification.md).
// Exit status: 0 every case passed, 1 a case failed, 2 bad usage (an unknown case), 3 the files could not
// be written.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "verification/report.hpp"
#include "verification/suite.hpp"

void add_verify_command(CLI::App& app) {
  using namespace viaduct;
  using namespace viaduct::cli;
  auto* cmd = app.add_subcommand(
      "verify", "Run the verification suite; write DIR/verification.html, .pdf and .json (docs/verification.md)");
  static std::string dir = "viaduct-verification", markdown, python;
  static std::vector<std::string> only;
  static bool full = false, no_pdf = false, list = false, quiet = false;
  cmd->add_option("-o,--output", dir, "output folder (default viaduct-verification)");
  cmd->add_flag("--full", full, "also the slow cases, and the long variants (15 realisations in §4.2)");
  cmd->add_option("--only", only, "run only these case ids (or prefixes ending in '.', e.g. beam.)");
  cmd->add_flag("--no-pdf", no_pdf, "write the JSON and HTML only");
  cmd->add_option("--markdown", markdown, "also write the Markdown summary to FILE (docs/verification.md)");
  cmd->add_option("--python", python, "Python interpreter with matplotlib (default $VIADUCT_PYTHON or /usr/bin/python3)");
  cmd->add_flag("--list", list, "list the cases and exit");
  cmd->add_flag("-q,--quiet", quiet, "no progress messages");
  cmd->callback([] {
    run_guarded([] {
      if (list) {
        for (const auto& c : verification::all_cases())
          std::cout << c.id << (c.slow ? "  [slow]" : "") << "  " << c.title << "\n";
        return 0;
      }
      for (const auto& id : only) {
        bool known = false;
        for (const auto& c : verification::all_cases())
          known = known || c.id == id || (!id.empty() && id.back() == '.' && c.id.rfind(id, 0) == 0);
        if (!known) throw std::invalid_argument("--only " + id + ": no such verification case (see viaduct verify --list)");
      }
      verification::SuiteOptions so;
      so.full = full;
      so.only = only;
      so.on_case_done = [](const verification::CaseResult& r) {
        if (quiet) return;
        std::cerr << (r.passed ? "  pass  " : "  FAIL  ") << r.id << "  (" << verification::format_value(r.wall_time_s) << " s)"
                  << (r.failure.empty() ? "" : ": " + r.failure) << "\n";
      };
      if (!quiet) std::cerr << "viaduct verify: running the verification suite" << (full ? " (full)" : "") << "\n";
      const verification::SuiteResult s = verification::run_suite(so);
      verification::ManualOptions mo;
      mo.python = python;
      mo.pdf = !no_pdf;
      mo.command = invoked_command();
      mo.quiet = quiet;
      try {
        const auto files = verification::write_manual(dir, s, mo);
        if (!markdown.empty()) {
          std::ofstream md(markdown, std::ios::trunc);
          md << verification::markdown_summary(
              s, "viaduct verify" + std::string(full ? " --full" : "") + " --markdown docs/verification.md");
          if (!md) throw std::runtime_error("cannot write " + markdown);
        }
        std::cout << "viaduct verify: " << s.cases.size() - s.n_failed << "/" << s.cases.size() << " cases passed in "
                  << verification::format_value(s.wall_time_s) << " s; " << files.json.string() << ", " << files.html.string()
                  << (files.pdf.empty() ? "" : ", " + files.pdf.string()) << "\n";
      } catch (const std::exception& e) {
        std::cerr << "viaduct verify: " << e.what() << "\n";
        return 3;
      }
      return verification::exit_status(s);
    });
  });
}
