#pragma once
// The verification manual: DIR/verification.json (the contract of suite.hpp), DIR/verification.html
// (self-contained, figures embedded) and DIR/verification.pdf, rendered from one reports::Document by the
// compliance report's machinery (reports/html.hpp, reports/plots.py via reports/plotting.hpp). Without
// matplotlib the HTML (no figures) and the JSON are written and a warning says what to install.
// Also the Markdown summary of docs/verification.md.

#include <filesystem>
#include <string>
#include <vector>

#include "verification/suite.hpp"

namespace viaduct::verification {

struct ManualOptions {
  std::string python;  // "" = reports::default_python()
  bool pdf = true;
  std::string command;  // the command that ran the suite, for the title block
  bool quiet = false;
};

struct ManualFiles {
  std::filesystem::path json, html, pdf;  // empty when not written
  std::vector<std::string> warnings;
  bool plots = false;  // figures drawn (matplotlib available)
};

// Throws std::runtime_error when a file cannot be written.
ManualFiles write_manual(const std::filesystem::path& dir, const SuiteResult& suite, const ManualOptions& options = {});

// The Markdown summary (docs/verification.md): date, version, command, one row per case.
std::string markdown_summary(const SuiteResult& suite, const std::string& command);

// 0 every case passed, 1 a case failed (the `viaduct verify` exit status before I/O errors).
inline int exit_status(const SuiteResult& s) { return s.passed() ? 0 : 1; }

// Four significant digits, "—" for NaN.
std::string format_value(double x);

}  // namespace viaduct::verification
