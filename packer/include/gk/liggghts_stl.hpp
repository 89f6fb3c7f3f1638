#pragma once
// Plates for LIGGGHTS mesh walls. This LIGGGHTS build has no `fix mesh/surface ... generate`,
// so the plates are written as ASCII STL files at z = 0 and moved into place by the fix.
#include <string>

#include "gk/packing.hpp"

namespace gk {

// A horizontal plate at z = 0 covering the container's cross-section with a margin.
void write_plate_stl(const std::string& path, const Container& c, double margin);

}  // namespace gk
