#pragma once
// What a run folder holds, read without judging it: the report renders what is there and lists what is
// missing, so a folder from an older or a stopped run still gets a report.
//   campaign (`viaduct run`, docs/campaign.md): summary.json, campaign.json, cases.csv, results.sqlite
//     (meta, and the stored histories when outputs.keep_histories);
//   passage (`viaduct simulate`, docs/model-format.md): summary.json, history.csv (and model.json from
//     `viaduct demo`).

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace viaduct::reports {

// The folder cannot be reported at all (it does not exist, or holds no summary.json): exit status 2.
struct ReportInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A CSV file as text cells (RFC 4180 quoting); numbers are parsed where used.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  // -1 when absent
  // The column as numbers (NaN where a cell is blank or not a number); empty when the column is absent.
  std::vector<double> numbers(const std::string& name) const;
};
CsvTable parse_csv(const std::string& text);

enum class FolderKind { campaign, passage };

struct RunFolder {
  std::filesystem::path dir;
  FolderKind kind = FolderKind::campaign;
  nlohmann::json summary;       // summary.json (an object)
  nlohmann::json campaign;      // the normalised campaign (campaign.json, else results.sqlite meta); null if neither
  std::string campaign_source;  // "campaign.json", "results.sqlite" or ""
  std::map<std::string, std::string> store_meta;  // results.sqlite meta table without the campaign
  std::size_t n_stored_cases = 0;                 // rows of results.sqlite's cases table
  std::optional<CsvTable> cases;                  // cases.csv
  std::optional<CsvTable> history;                // passage: history.csv; campaign: the governing case's stored history
  std::string history_case;                       // campaign: the key of that case
  nlohmann::json model;                           // passage: model.json when present
  std::map<std::string, std::uintmax_t> files;    // regular files in DIR and their sizes
  std::vector<std::string> missing;               // what could not be read, in words, for the report
};

// Throws ReportInputError when DIR is not a folder or has no readable summary.json; anything else that
// is missing or unreadable is recorded in `missing`.
RunFolder read_run_folder(const std::filesystem::path& dir);

// summary.json's governing.overall.case (the key of the case with the largest deck acceleration), or null.
const nlohmann::json& summary_governing_case(const nlohmann::json& summary);

}  // namespace viaduct::reports
