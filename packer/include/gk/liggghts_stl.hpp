#pragma once
// Plates for LIGGGHTS mesh walls. This LIGGGHTS build has no `fix mesh/surface ... generate`,
// so the plates are written as ASCII STL files at z = 0 and moved into place by the fix.
#include <string>

#include "gk/packing.hpp"

namespace gk {

// A horizontal plate at z = 0 covering the container's cross-section with a margin.
void write_plate_stl(const std::string& path, const Domain& c, double margin);

// One equilateral triangle at height z whose incircle covers the cross-section plus margin:
// no triangle edge lies under a grain, so every plate contact is a face contact (a grain over
// a shared edge could otherwise be seen by two triangles).
void write_single_triangle_plate_stl(const std::string& path, const Domain& c, double z, double margin);
// Distance from the axis to the corners of that triangle.
double plate_triangle_circumradius(const Domain& c, double margin);

}  // namespace gk
