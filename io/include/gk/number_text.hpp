#pragma once
// Numbers in the human-readable tables and progress lines of the stage CLIs: a value that is
// not defined (NaN; inf) prints as "-", never as "nan". The JSON summaries carry null for it
// (nlohmann writes a non-finite double as null), the HDF5 attributes leave it out, and the TSV
// tables of the pipeline keep "nan" as their missing-value marker for the scripts.
// Header-only, on fmt: every CLI links fmt::fmt.
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>

namespace gk {

// `spec` is a fmt replacement field for one double, e.g. "{:.4f}"; pad the result with "{:>8}".
inline std::string number_or_dash(double v, std::string_view spec) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string("-");
}

}  // namespace gk
