#pragma once
// Tables and regression snapshots of the pipeline, built from the stages' JSON summaries.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gk {

// Reads a JSON file; throws InputError naming the file when missing or malformed.
nlohmann::json read_json_file(const std::string& path);

// The stage summaries of a case directory: thermal.json is required, the others optional.
inline constexpr const char* kThermalSummary = "thermal.json";
inline constexpr const char* kSnapshotSummary = "snapshot.json";
inline constexpr const char* kStructureSummary = "structure.json";
inline constexpr const char* kTensorSummary = "tensor.json";
inline constexpr const char* kScaledSummary = "scaled.json";
inline constexpr const char* kCaseSummaries[] = {kThermalSummary, kSnapshotSummary, kStructureSummary, kTensorSummary,
                                                 kScaledSummary};

// `key` of the summary `file`; per_solve: of the row's entry in its "solves" array.
struct ColumnSource {
  const char* file;
  const char* key;
  bool per_solve = false;
};
struct TableColumn {
  const char* name;                  // TSV header
  std::vector<ColumnSource> sources; // the first that holds the key (not null) gives the value; none: the case name
  const char* otherwise = "nan";     // when no source holds it
};
// Columns of the study table, in order: the one list the header and every row follow.
const std::vector<TableColumn>& table_columns();
// Rows of one case directory (one per thermal solve), one value per table_columns() entry.
std::vector<std::vector<std::string>> table_rows(const std::string& case_name, const std::string& dir);
// `rows` are CASE=DIR; writes a TSV (header comment with the command line) atomically.
int write_table(const std::vector<std::string>& rows, const std::string& out, const std::string& cmdline);

// Regression values of one case: mean phi_V, mean S6, per solve k_eff (both) and heat balance.
nlohmann::json regression_case(const std::string& dir);
int regress_merge(const std::vector<std::string>& cases, const std::string& out);

struct RegressionReport {
  int checked = 0;
  std::vector<std::string> failures;  // one readable line each
  std::vector<std::string> lines;     // every comparison
};
// Compares every value of `expected` with `actual`: relative difference <= rtol (per-case
// override), nulls must match, heat balance of `actual` <= balance_max, same cases and solves.
RegressionReport compare_regression(const nlohmann::json& expected, const nlohmann::json& actual, double rtol,
                                    const std::vector<std::pair<std::string, double>>& case_rtol,
                                    double balance_max);
int regress_compare(const std::string& expected, const std::string& actual, double rtol,
                    const std::vector<std::string>& case_rtol, double balance_max,
                    const std::vector<std::string>& only = {});

// "NAME=VALUE" -> pair; throws InputError when '=' is missing.
std::pair<std::string, std::string> split_assignment(const std::string& s, const std::string& option);

}  // namespace gk
