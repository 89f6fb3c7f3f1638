// Issue 21, one reader: gk::TomlReader's typed getters, ranges, unknown keys and --set
// overrides, and the packer config read through it (packer run --set).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cmath>

#include "cli_run.hpp"
#include "gk/error.hpp"
#include "gk/run_config.hpp"
#include "gk/toml_reader.hpp"

namespace {

using gk::Range;
using gk::TomlReader;

const char* kText = R"(
[a]
x = 2.5
n = 7
word = "hello"
on = true
list = [1.0, 2, 3e2]
)";

TomlReader reader() { return TomlReader::from_text(kText, "t.toml"); }

// The InputError `f` throws, or a failure.
template <class F>
gk::InputError error_of(F f) {
  try {
    f();
  } catch (const gk::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return gk::InputError("", "", "");
}

TEST(TomlReader, TypedGettersReadValuesAndDefaults) {
  const TomlReader r = reader();
  EXPECT_EQ(r.number("a", "x", 0), 2.5);
  EXPECT_EQ(r.number("a", "n", 0), 7);  // an integer is a number
  EXPECT_EQ(r.number("a", "missing", 4.5), 4.5);
  EXPECT_EQ(r.integer("a", "n", 0, 0, 10), 7);
  EXPECT_EQ(r.text("a", "word", ""), "hello");
  EXPECT_TRUE(r.flag("a", "on", false));
  EXPECT_EQ(r.numbers("a", "list"), (std::vector<double>{1, 2, 300}));
  EXPECT_TRUE(r.numbers("a", "none").empty());
  EXPECT_FALSE(r.optional_number("b", "x"));
}

TEST(TomlReader, WrongTypesNameFileFieldAndFix) {
  const TomlReader r = reader();
  for (const auto& [e, problem] : std::vector<std::pair<gk::InputError, std::string>>{
           {error_of([&] { r.number("a", "word", 0); }), "must be a number"},
           {error_of([&] { r.number("a", "on", 0); }), "must be a number"},
           {error_of([&] { r.text("a", "x", ""); }), "must be a string"},
           {error_of([&] { r.flag("a", "n", false); }), "must be true or false"},
           {error_of([&] { r.numbers("a", "x"); }), "must be a list of numbers"},
           {error_of([&] { r.integer("a", "x", 0, 0, 10); }), "must be a whole number in [0, 10], got 2.5"},
           {error_of([&] { r.required_number("a", "y"); }), "is missing"}}) {
    EXPECT_EQ(e.file(), "t.toml") << e.what();
    EXPECT_EQ(e.field().substr(0, 2), "a.") << e.what();
    EXPECT_EQ(e.problem(), problem) << e.what();
    EXPECT_FALSE(e.fix().empty()) << e.what();
  }
}

TEST(TomlReader, RangesAreChecked) {
  const TomlReader r = reader();
  const auto below = error_of([&] { r.number("a", "x", 0, Range{3, 4, false, false, "m"}); });
  EXPECT_STREQ(below.what(), "t.toml: a.x: must lie in [3, 4] (m), got 2.5 (fix: give a number [3, 4] (m), without a unit suffix)");
  EXPECT_EQ(r.number("a", "x", 0, Range{2.5, 4}), 2.5);  // closed ends
  EXPECT_THROW(r.number("a", "x", 0, Range{2.5, 4, true}), gk::InputError);
  const auto positive = error_of([&] { r.numbers("a", "list", Range{0, 100, true, false, "Pa"}); });
  EXPECT_EQ(positive.problem(), "must lie in (0, 100] (Pa), got 300");
  EXPECT_EQ(error_of([&] { r.integer("a", "n", 0, 8, 9); }).problem(), "must be a whole number in [8, 9], got 7");
  EXPECT_THROW(gk::check_range("f", "k", std::nan(""), Range{}), gk::InputError);
  EXPECT_EQ(error_of([&] { gk::check_range("f", "k", -1, Range::positive("K")); }).problem(),
            "must be a positive number (K), got -1");
}

TEST(TomlReader, UnknownSectionsAndKeysAreRefused) {
  const TomlReader r = reader();
  const auto key = error_of([&] { r.check_schema({{"a", {"x", "n", "word", "on"}}}, "see the README"); });
  EXPECT_EQ(key.field(), "a.list");
  EXPECT_EQ(key.problem(), "unknown key");
  EXPECT_EQ(key.fix(), "known keys of [a]: n, on, word, x; see the README");
  const auto section = error_of([&] { r.check_schema({{"b", {}}}, ""); });
  EXPECT_EQ(section.field(), "a");
  EXPECT_EQ(section.problem(), "unknown section");
  EXPECT_NO_THROW(r.check_schema({{"a", {"x", "n", "word", "on", "list"}}}, ""));
  const auto syntax = error_of([] { TomlReader::from_text("[a\n", "bad.toml"); });
  EXPECT_EQ(syntax.file(), "bad.toml");
  EXPECT_EQ(syntax.field(), "line 1");
  EXPECT_EQ(syntax.fix(), "fix the TOML syntax");
  EXPECT_EQ(error_of([] { TomlReader::from_file("/nonexistent/x.toml"); }).problem(), "file does not exist");
}

TEST(TomlReader, SetOverridesValuesAsTomlOrWords) {
  TomlReader r = reader();
  r.set("a.x=1e3");
  r.set("a.word=bare-word");
  r.set("b.list=[4, 5]");
  EXPECT_EQ(r.number("a", "x", 0), 1e3);
  EXPECT_EQ(r.text("a", "word", ""), "bare-word");
  EXPECT_EQ(r.numbers("b", "list"), (std::vector<double>{4, 5}));
  for (const std::string bad : {"a.x", "x=1", ".x=1", "a.=1"}) {
    const auto e = error_of([&] { r.set(bad); });
    EXPECT_EQ(e.file(), "--set") << e.what();
    EXPECT_FALSE(e.fix().empty()) << e.what();
  }
}

// Path inside configs/packer so that "../materials.toml" resolves (tests run in the source dir).
const std::string kPacker = "configs/packer/small.toml";

TEST(PackerSet, OverridesReplaceKeysAndAreRecorded) {
  const gk::RunConfig plain = gk::load_run_config(kPacker);
  const gk::RunConfig set =
      gk::load_run_config(kPacker, {"compress.target_pressure=2e5", "grains.count=1000", "run.material=glass"});
  EXPECT_EQ(set.target_pressure, 2e5);
  EXPECT_EQ(set.count, 1000);
  EXPECT_EQ(set.radii, plain.radii);
  EXPECT_NE(set.text.find("# packer run --set compress.target_pressure=2e5"), std::string::npos);
  EXPECT_EQ(plain.text.find("--set"), std::string::npos);
}

TEST(PackerSet, OverridesPassTheSameChecks) {
  for (const auto& [set, field] : std::vector<std::pair<std::string, std::string>>{
           {"grains.cuont=3", "grains.cuont"},
           {"grains.count=2.5", "grains.count"},
           {"grains.radius=-1", "grains.radius"},
           {"run.seed=-1", "run.seed"},
           {"vibrate.until_steady=yes", "vibrate.until_steady"},
           {"compress.target_pressure=1e9", "compress.target_pressure"}}) {
    const auto e = error_of([&] { gk::load_run_config(kPacker, {set}); });
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.file(), kPacker) << e.what();
  }
}

TEST(PackerSet, CliRefusesABadOverrideWithExitTwoAndWritesNothing) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gk_packer_set";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "p.h5").string();
  const auto r = gk::test::run(gk::test::bin("packer/packer") + " run " + kPacker + " --set grains.radius=1.15 --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(kPacker + ": grains.radius: radius above 0.5 m"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "p.liggghts"));
}

}  // namespace
