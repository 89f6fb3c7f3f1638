#pragma once
// Tables and regression snapshots of the pipeline, built from the stages' JSON summaries.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gk {

// Reads a JSON file; throws InputError naming the file when missing or malformed.
nlohmann::json read_json_file(const std::string& path);

// Columns of the study table, in order.
const std::vector<std::string>& table_columns();
// Rows of one case directory (one per thermal solve). DIR holds thermal.json and, when present,
// snapshot.json, structure.json, tensor.json, scaled.json.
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
