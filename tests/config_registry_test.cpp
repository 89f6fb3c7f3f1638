// Issue 21, one registry: every named value in `thermal --help`, accepted by the config and
// written in the docs comes from the one table of its family (gk/thermal_options.hpp).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "gk/error.hpp"
#include "gk/thermal_config.hpp"
#include "gk/thermal_options.hpp"

namespace {

using gk::test::bin;
using gk::test::run;
using Names = std::map<std::string, std::vector<std::string>>;  // key -> names, in table order

Names registry() {
  Names out;
  for (const gk::ChoiceFamily& f : gk::thermal_choice_families()) out[f.key] = f.names;
  return out;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& s, const std::string& sep) {
  std::vector<std::string> out;
  size_t at = 0;
  for (size_t next; (next = s.find(sep, at)) != std::string::npos; at = next + sep.size()) out.push_back(s.substr(at, next - at));
  out.push_back(s.substr(at));
  return out;
}

TEST(ConfigRegistry, FamiliesAreDistinctAndNamesUnique) {
  const auto families = gk::thermal_choice_families();
  EXPECT_EQ(registry().size(), families.size());  // no key twice
  for (const auto& f : families) {
    EXPECT_FALSE(f.names.empty()) << f.key;
    EXPECT_EQ(f.names.size(), f.descriptions.size()) << f.key;
    for (size_t i = 0; i < f.names.size(); ++i) {
      EXPECT_FALSE(f.descriptions[i].empty()) << f.key << " " << f.names[i];
      for (size_t j = i + 1; j < f.names.size(); ++j) EXPECT_NE(f.names[i], f.names[j]) << f.key;
    }
  }
}

// The footer of `thermal --help`: "  KEY   a | b | c".
TEST(ConfigRegistry, HelpListsExactlyTheTables) {
  const auto r = run(bin("thermal/thermal") + " --help");
  ASSERT_EQ(r.code, 0) << r.output;
  const size_t at = r.output.find("Config keys with named values");
  ASSERT_NE(at, std::string::npos) << r.output;
  Names help;
  std::istringstream lines(r.output.substr(at));
  std::string line;
  std::getline(lines, line);
  const std::regex row(R"(^\s+(\S+)\s+(.+?)\s*$)");
  while (std::getline(lines, line)) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) break;
    for (const std::string& v : split(m[2], " | "))
      if (v.find(' ') == std::string::npos) help[m[1]].push_back(v);  // "a number in ..." is no name
  }
  EXPECT_EQ(help, registry());
  const auto solve = run(bin("thermal/thermal") + " solve --help");
  EXPECT_NE(solve.output.find(gk::solver_choices().family().help()), std::string::npos) << solve.output;
}

// docs/thermal-model.md, "Config keys with named values": one row per family.
TEST(ConfigRegistry, DocsTableListsExactlyTheTables) {
  const std::string doc = read("docs/thermal-model.md");
  const size_t at = doc.find("## Config keys with named values");
  ASSERT_NE(at, std::string::npos);
  const std::string section = doc.substr(at, doc.find("\n## ", at + 1) - at);
  Names docs;
  const std::regex row(R"(\n\| `([a-z_]+\.[a-z_]+)` \| ([^|\n]+) \|)"), name("`([^`]+)`");
  for (std::sregex_iterator m(section.begin(), section.end(), row), end; m != end; ++m) {
    const std::string values = (*m)[2];
    for (std::sregex_iterator n(values.begin(), values.end(), name); n != end; ++n) docs[(*m)[1]].push_back((*n)[1]);
  }
  EXPECT_EQ(docs, registry());
}

// Every `KEY=VALUE` / `KEY = "VALUE"` of a family in the README and the docs names a value of its table.
TEST(ConfigRegistry, DocsAndReadmeUseOnlyRegisteredNames) {
  const Names names = registry();
  const std::regex use(R"(([a-z]+\.[a-z_]+) ?= ?"?([A-Za-z][A-Za-z0-9_-]*))");
  size_t checked = 0;
  for (const std::string file : {"README.md", "docs/thermal-model.md", "pipeline/README.md"}) {
    const std::string text = read(file);
    ASSERT_FALSE(text.empty()) << file;
    for (std::sregex_iterator m(text.begin(), text.end(), use), end; m != end; ++m) {
      const auto family = names.find((*m)[1]);
      if (family == names.end()) continue;
      const std::string v = (*m)[2];
      EXPECT_NE(std::find(family->second.begin(), family->second.end(), v), family->second.end())
          << file << ": " << (*m)[0] << " is not a value of " << family->first;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10u);
}

// Each name is accepted by the config (a refusal is of a combination, not of the name), and an
// unknown one is refused naming the key and listing exactly the table's names.
TEST(ConfigRegistry, ConfigAcceptsExactlyTheTables) {
  for (const gk::ChoiceFamily& f : gk::thermal_choice_families()) {
    for (const std::string& v : f.names) {
      try {
        (void)gk::load_thermal_config("", {f.key + "=" + v}, gk::default_database_dir());
      } catch (const gk::InputError& e) {
        EXPECT_EQ(e.problem().find("unknown value"), std::string::npos) << e.what();
      }
    }
    try {
      (void)gk::load_thermal_config("", {f.key + "=no-such-name"}, gk::default_database_dir());
      ADD_FAILURE() << f.key << " accepted no-such-name";
    } catch (const gk::InputError& e) {
      EXPECT_EQ(e.field(), f.key) << e.what();
      EXPECT_EQ(e.fix(), "use " + f.listed()) << e.what();
      EXPECT_EQ(e.file(), "<defaults>");
    }
  }
}

TEST(ConfigRegistry, ParsedOnceIntoEnums) {
  const gk::ThermalConfig c = gk::load_thermal_config(
      "", {"model.cylinders=off", "model.contact_radius=lens", "solver.name=pcg", "solver.initial_guess=uniform"},
      gk::default_database_dir());
  EXPECT_EQ(c.cylinders, gk::Cylinders::Off);
  EXPECT_EQ(c.contact_radius, gk::ContactRadius::Lens);
  EXPECT_EQ(c.solver, gk::SolverKind::Pcg);
  EXPECT_EQ(c.initial_guess, gk::InitialGuess::Uniform);
  EXPECT_STREQ(gk::model_choices().name(c.model), "modified-bob");
}

}  // namespace
