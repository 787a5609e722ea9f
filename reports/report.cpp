#include "reports/report.hpp"

#include "engine/build_info.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>

#include "reports/document.hpp"
#include "reports/html.hpp"
#include "reports/plotting.hpp"
#include "reports/temp_dir.hpp"
#include "reports/run_folder.hpp"

namespace viaduct::reports {
namespace fs = std::filesystem;

namespace {

constexpr const char* install_hint =
    "install the plotting dependency with `apt-get install -y python3-matplotlib` (Debian), then run "
    "`viaduct report DIR` again";

void write_atomically(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace

const char* to_string(ReportStatus s) {
  switch (s) {
    case ReportStatus::complete: return "complete";
    case ReportStatus::without_plots: return "without_plots";
    case ReportStatus::failed: return "failed";
  }
  return "?";
}

int exit_status(const ReportResult& r) {
  if (r.status != ReportStatus::failed) return 0;
  return r.html.empty() && r.error.find("cannot write") == std::string::npos ? 2 : 3;
}

ReportResult write_report(const fs::path& dir, const ReportOptions& opt) {
  ReportResult res;
  auto warn = [&](const std::string& w) {
    res.warnings.push_back(w);
    if (!opt.quiet) std::cerr << "viaduct report: warning: " << w << "\n";
  };
  RunFolder folder;
  try {
    folder = read_run_folder(dir);
  } catch (const std::exception& e) {
    res.error = e.what();
    if (!opt.quiet) std::cerr << "viaduct report: " << res.error << "\n";
    return res;
  }
  res.missing = folder.missing;
  try {
    const std::string python = opt.python.empty() ? default_python() : opt.python;
    std::string why;
    const auto mpl = probe_matplotlib(python, &why);
    DocumentOptions dopt;
    dopt.command = opt.command;
    dopt.report_version = VIADUCT_VERSION;
    dopt.generated_utc = viaduct::utc_now();
    dopt.matplotlib = mpl.value_or("");
    const Document doc = build_document(folder, dopt);
    res.missing = doc.missing;

    std::map<std::string, std::string> png;
    std::string no_plots;
    bool pdf_written = false;
    if (!mpl) {
      no_plots = "No figures and no PDF: " + why + "; " + install_hint + ".";
      warn(why + "; " + install_hint);
    } else {
      TempDir tmp("viaduct-report");
      const PlotOutput out = render_with_matplotlib(doc, python, tmp.path(), opt.pdf ? dir / "report.pdf" : fs::path());
      if (!out.ok) {
        no_plots = "No figures and no PDF: plots.py failed (" + out.message.substr(0, 400) + ").";
        warn("plots.py failed: " + out.message);
      } else {
        png = out.png;
        pdf_written = out.pdf_written;
        if (opt.keep_figures && !png.empty()) {
          const fs::path fig_dir = dir / "report-figures";
          fs::create_directories(fig_dir);
          for (const auto& [id, bytes] : png) {
            write_atomically(fig_dir / (id + ".png"), bytes);
            res.figures.push_back(fig_dir / (id + ".png"));
          }
        }
      }
    }
    write_atomically(dir / "report.html", render_html(doc, png, no_plots));
    res.html = dir / "report.html";
    if (pdf_written) res.pdf = dir / "report.pdf";
    res.status = no_plots.empty() ? ReportStatus::complete : ReportStatus::without_plots;
    if (!opt.quiet) {
      std::cerr << "viaduct report: wrote " << res.html.string();
      if (!res.pdf.empty()) std::cerr << " and " << res.pdf.string();
      std::cerr << " (" << png.size() << " figures";
      if (!res.missing.empty()) std::cerr << "; " << res.missing.size() << " item(s) not available, listed in the report";
      std::cerr << ")\n";
    }
  } catch (const std::exception& e) {
    res.status = ReportStatus::failed;
    res.error = std::string("cannot write the report: ") + e.what();
    if (!opt.quiet) std::cerr << "viaduct report: " << res.error << "\n";
  }
  return res;
}

}  // namespace viaduct::reports
