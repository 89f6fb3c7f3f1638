#pragma once
// Helpers of the DEM tests: where the binaries are, and whole-file reads.
#include <cstdlib>
#include <fstream>
#include <sstream>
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

}  // namespace gk_test
