#include "gk/liggghts_stl.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace gk {
namespace {

void facet(std::ofstream& out, double x0, double y0, double x1, double y1, double x2, double y2, double z = 0) {
  out << " facet normal 0 0 1\n  outer loop\n";
  out << "   vertex " << x0 << " " << y0 << " " << z << "\n";
  out << "   vertex " << x1 << " " << y1 << " " << z << "\n";
  out << "   vertex " << x2 << " " << y2 << " " << z << "\n";
  out << "  endloop\n endfacet\n";
}

}  // namespace

void write_plate_stl(const std::string& path, const Domain& c, double margin) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write plate mesh " + path);
  out.precision(12);
  out << "solid plate\n";
  if (c.is_cylinder()) {
    const int n = 48;
    // The inscribed polygon must still cover the circle plus margin.
    const double r = (c.radius + margin) / std::cos(M_PI / n);
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
      facet(out, c.center_x, c.center_y, c.center_x + r * std::cos(a0), c.center_y + r * std::sin(a0),
            c.center_x + r * std::cos(a1), c.center_y + r * std::sin(a1));
    }
  } else {
    const double x0 = c.x_min - margin, x1 = c.x_max + margin, y0 = c.y_min - margin, y1 = c.y_max + margin;
    facet(out, x0, y0, x1, y0, x1, y1);
    facet(out, x0, y0, x1, y1, x0, y1);
  }
  out << "endsolid plate\n";
  if (!out) throw std::runtime_error("cannot write plate mesh " + path);
}

void write_single_triangle_plate_stl(const std::string& path, const Domain& c, double z, double margin) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write plate mesh " + path);
  out.precision(17);  // the plate plane must be the packing's to the last bit
  const double cx = c.axis_x(), cy = c.axis_y();
  const double r = plate_triangle_circumradius(c, margin);
  out << "solid plate\n";
  facet(out, cx, cy + r, cx - r * std::sqrt(3.0) / 2, cy - r / 2, cx + r * std::sqrt(3.0) / 2, cy - r / 2, z);
  out << "endsolid plate\n";
  if (!out) throw std::runtime_error("cannot write plate mesh " + path);
}

double plate_triangle_circumradius(const Domain& c, double margin) {
  return 2 * (c.lateral_circumradius() + margin);  // an equilateral triangle's incircle has half its circumradius
}

}  // namespace gk
