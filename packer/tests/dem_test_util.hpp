#pragma once
// Helpers of the DEM tests: where the binaries are, and whole-file reads.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gk_test {

// GK_BIN (set by ctest) or ./build.
inline std::string bin() {
  const char* b = std::getenv("GK_BIN");
  return b ? b : "build";
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with its first `from` replaced by `to` (a config edit); throws if `from` is missing.
inline std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("the config has no '" + from + "'");
  return text.replace(at, from.size(), to);
}

}  // namespace gk_test
