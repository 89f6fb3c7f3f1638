#pragma once
// Shared error handling for the stage CLIs: input errors exit 2, anything else exits 1.
#include <cstdio>
#include <exception>
#include <functional>

#include "gk/error.hpp"

namespace gk {

inline int guarded_main(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace gk
