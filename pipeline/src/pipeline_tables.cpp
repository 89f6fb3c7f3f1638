#include "gk/pipeline_tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "gk/atomic_file.hpp"
#include "gk/error.hpp"
#include "gk/path_guard.hpp"

namespace gk {
namespace fs = std::filesystem;

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open", "run the step that writes it first");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The stages print a one-line JSON summary; a file may hold it as its last non-empty line.
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

std::pair<std::string, std::string> split_assignment(const std::string& s, const std::string& option) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
    throw InputError("", option, fmt::format("'{}' is not NAME=VALUE", s), "write e.g. D30=runs/paper/D30/s1");
  return {s.substr(0, eq), s.substr(eq + 1)};
}

const std::vector<TableColumn>& table_columns() {
  const auto snapshot = [](const char* key) { return ColumnSource{kSnapshotSummary, key}; };
  const auto structure = [](const char* key) { return ColumnSource{kStructureSummary, key}; };
  const auto scaled = [](const char* key) { return ColumnSource{kScaledSummary, key}; };
  const auto solve = [](const char* key) { return ColumnSource{kThermalSummary, key, true}; };
  const auto tensor = [](const char* key) { return ColumnSource{kTensorSummary, key, true}; };
  const auto same = [](const char* name, ColumnSource (*from)(const char*)) { return TableColumn{name, {from(name)}}; };
  static const std::vector<TableColumn> c{
      {"case", {}},
      {"label", {snapshot("label"), scaled("source_label")}},  // a scaled packing names its source snapshot
      {"vibration_s", {snapshot("vibration_s")}},
      {"load_Pa", {snapshot("load_Pa")}},
      {"grains", {{kThermalSummary, "grains"}}},
      {"phi_container", {scaled("phi_container"), snapshot("phi_container")}},
      same("mean_phi_V", structure),
      same("mean_S6", structure),
      same("ordered_fraction", structure),
      same("mean_coordination", structure),
      {"radius_factor", {scaled("factor")}, "1"},
      {"pressure_Pa", {solve("pressure")}},
      same("alpha_mean", solve),
      same("chi_mean", solve),
      same("k_eff_flux", solve),
      same("k_eff_gradient", solve),
      same("heat_balance", solve),
      same("pair_contacts", solve),
      same("excluded_grains", solve),
      same("kzz_volume_mean", tensor),
      same("kzz_volume_mean_interior", tensor),
      same("mean_theta_z", tensor),
      same("pearson_S6_kzz", tensor),
      same("pearson_S6_theta_z", tensor),
      same("pearson_phiV_kzz", tensor),
      same("pearson_S6_Hflow", tensor),
      same("pearson_S6_kzz_lo", tensor),
      same("pearson_S6_kzz_hi", tensor),
      same("pearson_S6_theta_z_lo", tensor),
      same("pearson_S6_theta_z_hi", tensor),
      same("pearson_phiV_kzz_lo", tensor),
      same("pearson_phiV_kzz_hi", tensor),
      same("pearson_S6_Hflow_lo", tensor),
      same("pearson_S6_Hflow_hi", tensor)};
  return c;
}

namespace {

std::string num(const nlohmann::json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return fmt::format("{:.12g}", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return "nan";
}

nlohmann::json optional_json(const fs::path& p) {
  return fs::exists(p) ? read_json_file(p.string()) : nlohmann::json::object();
}

double as_double(const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); }

// Entry k of a summary's "solves" array; an empty object when it has none.
const nlohmann::json& solve_entry(const nlohmann::json& summary, size_t k) {
  static const nlohmann::json none = nlohmann::json::object();
  const auto it = summary.find("solves");
  return it != summary.end() && it->is_array() && k < it->size() ? (*it)[k] : none;
}

}  // namespace

std::vector<std::vector<std::string>> table_rows(const std::string& case_name, const std::string& dir) {
  const fs::path d(dir);
  std::map<std::string, nlohmann::json> summary;
  for (const char* f : kCaseSummaries)
    summary[f] = f == kThermalSummary ? read_json_file((d / f).string()) : optional_json(d / f);
  const nlohmann::json& th = summary[kThermalSummary];
  if (!th.contains("solves") || !th["solves"].is_array() || th["solves"].empty())
    throw InputError((d / kThermalSummary).string(), "solves", "no solves in the thermal summary");
  std::vector<std::vector<std::string>> rows;
  for (size_t k = 0; k < th["solves"].size(); ++k) {
    const nlohmann::json& t = solve_entry(summary[kTensorSummary], k);
    if (!t.empty()) {  // a tensor solve must be of the same pressure
      const auto value = [](const nlohmann::json& j, const char* key) {
        return j.is_object() && j.contains(key) ? as_double(j[key]) : NAN;
      };
      const double pt = value(t, "gas_pressure"), ps = value(th["solves"][k], "pressure");
      if (!(std::abs(pt - ps) <= 1e-9 * std::abs(ps)))
        throw InputError((d / kTensorSummary).string(), fmt::format("solves[{}].gas_pressure", k),
                         fmt::format("{} Pa does not match {} ({} Pa)", pt, kThermalSummary, ps),
                         "re-run structure correlate on this thermal result");
    }
    std::vector<std::string>& row = rows.emplace_back();
    for (const TableColumn& c : table_columns()) {
      std::string v = c.sources.empty() ? case_name : c.otherwise;
      for (const ColumnSource& s : c.sources) {
        const nlohmann::json& j = s.per_solve ? solve_entry(summary[s.file], k) : summary[s.file];
        if (const auto it = j.find(s.key); it != j.end() && !it->is_null()) {
          v = num(*it);
          break;
        }
      }
      row.push_back(std::move(v));
    }
  }
  return rows;
}

namespace {

// The stage summaries a case directory contributes (read by table_rows / regression_case).
std::vector<NamedPath> case_summaries(const std::vector<std::string>& specs, const std::string& option) {
  std::vector<NamedPath> in;
  for (const std::string& spec : specs) {
    const fs::path d(split_assignment(spec, option).second);
    for (const char* f : kCaseSummaries)
      in.push_back({option + " " + spec + " summary", (d / f).string()});
  }
  return in;
}

}  // namespace

int write_table(const std::vector<std::string>& rows, const std::string& out, const std::string& cmdline) {
  check_output_paths(case_summaries(rows, "--row"), {{"--out", out}});
  std::ostringstream o;
  o << "# " << cmdline << "\n";
  const auto& cols = table_columns();
  for (size_t i = 0; i < cols.size(); ++i) o << (i ? "\t" : "") << cols[i].name;
  o << "\n";
  size_t n = 0;
  for (const std::string& r : rows) {
    const auto [name, dir] = split_assignment(r, "--row");
    for (const auto& row : table_rows(name, dir)) {
      for (size_t i = 0; i < row.size(); ++i) o << (i ? "\t" : "") << row[i];
      o << "\n";
      ++n;
    }
  }
  write_text_atomic(out, o.str());
  fmt::print("{}: {} rows from {} cases\n", out, n, rows.size());
  return 0;
}

nlohmann::json regression_case(const std::string& dir) {
  const fs::path d(dir);
  const nlohmann::json th = read_json_file((d / kThermalSummary).string());
  const nlohmann::json st = read_json_file((d / kStructureSummary).string());
  nlohmann::json c;
  c["grains"] = th.at("grains");
  c["mean_phi_V"] = st.at("mean_phi_V");
  c["mean_S6"] = st.at("mean_S6");
  c["solves"] = nlohmann::json::array();
  for (const auto& s : th.at("solves"))
    c["solves"].push_back({{"pressure", s.at("pressure")},
                           {"k_eff_flux", s.at("k_eff_flux")},
                           {"k_eff_gradient", s.at("k_eff_gradient")},
                           {"heat_balance", s.at("heat_balance")}});
  return c;
}

int regress_merge(const std::vector<std::string>& cases, const std::string& out) {
  check_output_paths(case_summaries(cases, "--case"), {{"--out", out}});
  nlohmann::json j;
  j["format"] = "granular-keff/regression";
  j["note"] = "values recomputed by pipeline/tests/regress.sh; refresh with `make regress-update`";
  j["cases"] = nlohmann::json::object();
  for (const std::string& c : cases) {
    const auto [name, dir] = split_assignment(c, "--case");
    j["cases"][name] = regression_case(dir);
  }
  write_text_atomic(out, j.dump(2) + "\n");
  fmt::print("{}: {} cases\n", out, cases.size());
  return 0;
}

RegressionReport compare_regression(const nlohmann::json& expected, const nlohmann::json& actual, double rtol,
                                    const std::vector<std::pair<std::string, double>>& case_rtol,
                                    double balance_max) {
  RegressionReport r;
  auto fail = [&](const std::string& s) { r.failures.push_back(s); r.lines.push_back("FAIL " + s); };
  const auto& ec = expected.at("cases");
  const auto& ac = actual.at("cases");
  for (auto it = ac.begin(); it != ac.end(); ++it)
    if (!ec.contains(it.key())) fail(fmt::format("{}: case not in the expectations (run make regress-update)", it.key()));
  for (auto it = ec.begin(); it != ec.end(); ++it) {
    const std::string name = it.key();
    if (!ac.contains(name)) {
      fail(name + ": case missing from the recomputed values");
      continue;
    }
    double tol = rtol;
    for (const auto& [n, t] : case_rtol)
      if (n == name) tol = t;
    const auto& e = it.value();
    const auto& a = ac[name];
    auto value = [&](const std::string& what, const nlohmann::json& ev, const nlohmann::json& av) {
      ++r.checked;
      if (ev.is_null() || av.is_null()) {
        if (ev.is_null() != av.is_null()) fail(fmt::format("{}: {}: expected {} got {}", name, what, ev.dump(), av.dump()));
        else r.lines.push_back(fmt::format("ok   {}: {}: null", name, what));
        return;
      }
      const double x = ev.get<double>(), y = av.get<double>();
      const double rel = x == y ? 0.0 : std::abs(y - x) / std::max(std::abs(x), std::abs(y));
      const std::string line = fmt::format("{}: {}: expected {:.15g} got {:.15g} (rel {:.2e}, tol {:.1e})", name,
                                           what, x, y, rel, tol);
      if (!(rel <= tol)) fail(line);
      else r.lines.push_back("ok   " + line);
    };
    value("grains", e.at("grains"), a.at("grains"));
    value("mean_phi_V", e.at("mean_phi_V"), a.at("mean_phi_V"));
    value("mean_S6", e.at("mean_S6"), a.at("mean_S6"));
    const auto& es = e.at("solves");
    const auto& as = a.at("solves");
    if (es.size() != as.size()) {
      fail(fmt::format("{}: {} solves expected, {} recomputed", name, es.size(), as.size()));
      continue;
    }
    for (size_t k = 0; k < es.size(); ++k) {
      const std::string p = fmt::format("P={:g}", es[k].at("pressure").get<double>());
      value(p + " pressure", es[k].at("pressure"), as[k].at("pressure"));
      value(p + " k_eff_flux", es[k].at("k_eff_flux"), as[k].at("k_eff_flux"));
      value(p + " k_eff_gradient", es[k].at("k_eff_gradient"), as[k].at("k_eff_gradient"));
      ++r.checked;
      const double hb = as[k].at("heat_balance").get<double>();
      const std::string line = fmt::format("{}: {} heat_balance {:.3e} (must be <= {:.1e})", name, p, hb, balance_max);
      if (!(hb <= balance_max)) fail(line);
      else r.lines.push_back("ok   " + line);
    }
  }
  return r;
}

int regress_compare(const std::string& expected, const std::string& actual, double rtol,
                    const std::vector<std::string>& case_rtol, double balance_max,
                    const std::vector<std::string>& only) {
  std::vector<std::pair<std::string, double>> ct;
  for (const auto& c : case_rtol) {
    const auto [n, v] = split_assignment(c, "--case-rtol");
    try {
      ct.emplace_back(n, std::stod(v));
    } catch (const std::exception&) {
      throw InputError("", "--case-rtol", fmt::format("'{}' is not a number", v));
    }
  }
  nlohmann::json e = read_json_file(expected);
  const nlohmann::json a = read_json_file(actual);
  if (!only.empty()) {  // compare a subset of the expectations
    nlohmann::json sub = nlohmann::json::object();
    for (const auto& n : only) {
      if (!e.contains("cases") || !e["cases"].contains(n))
        throw InputError(expected, "cases." + n, "no such case", "run make regress-update");
      sub[n] = e["cases"][n];
    }
    e["cases"] = sub;
  }
  RegressionReport r;
  try {
    r = compare_regression(e, a, rtol, ct, balance_max);
  } catch (const nlohmann::json::exception& ex) {
    throw InputError(expected, "cases", std::string("malformed regression file: ") + ex.what(),
                     "regenerate it with make regress-update");
  }
  for (const auto& l : r.lines) fmt::print("{}\n", l);
  fmt::print("{} values checked, {} failed (rtol {:.1e})\n", r.checked, r.failures.size(), rtol);
  return r.failures.empty() ? 0 : 1;
}

}  // namespace gk
