#pragma once
// Shared error handling for the stage CLIs: input errors exit 2, anything else exits 1.
#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include "gk/error.hpp"

namespace gk {

// The command line as typed, for provenance.
inline std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

inline int guarded_main(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", InputError::printable(e.what()).c_str());
    return 1;
  }
}

}  // namespace gk
