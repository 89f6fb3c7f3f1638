// Every config the project ships is read by the parser of its stage without error: a broken file
// (a key given twice once made configs/thermal/default.toml unreadable) fails here, not in a
// user's first run.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "gk/error.hpp"
#include "gk/run_config.hpp"
#include "gk/thermal_config.hpp"

namespace {

namespace fs = std::filesystem;

// *.toml files of `dir` whose name starts (or not) with `prefix`, sorted.
std::vector<std::string> tomls(const std::string& dir, const std::string& prefix, bool with_prefix) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".toml") continue;
    if ((name.rfind(prefix, 0) == 0) == with_prefix) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedConfigs, EveryPackerConfigParses) {
  std::vector<std::string> files;
  for (const std::string dir : {"configs/packer", "configs/pipeline/small", "configs/pipeline/validation"})
    for (const std::string& f : tomls(dir, "thermal_", false)) files.push_back(f);
  ASSERT_GE(files.size(), 11u);  // 4 + 4 + 3 when this test was written
  for (const std::string& f : files) {
    try {
      const gk::RunConfig c = gk::load_run_config(f);
      EXPECT_GT(c.count, 0) << f;
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
}

TEST(ShippedConfigs, EveryThermalConfigParses) {
  std::vector<std::string> files = tomls("configs/thermal", "", true);
  for (const std::string& f : tomls("configs/pipeline", "", true))
    if (f.find("thermal") != std::string::npos) files.push_back(f);
  for (const std::string& f : tomls("configs/pipeline/validation", "thermal_", true)) files.push_back(f);
  ASSERT_GE(files.size(), 7u);  // 2 + 2 + 3 when this test was written
  for (const std::string& f : files) {
    try {
      const gk::ThermalConfig c = gk::load_thermal_config(f, {}, gk::default_database_dir());
      EXPECT_EQ(c.source, f);
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
}

}  // namespace
