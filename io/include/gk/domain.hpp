#pragma once
// The simulation domain every stage asks instead of switching on a container kind: a cylinder or
// a box with its axis along z, each box axis walled or periodic. Periodicity enters every
// displacement through displacement() (minimum image), as freud's Box does.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace gk {

using Vec3 = std::array<double, 3>;

// A plate of the bed. Its value is also the one sentinel that stands for it where a grain row or
// id would (a contact unit's other end, an overlap report's other grain): negative, never a row.
enum class Plate : int32_t { Bottom = -1, Top = -2 };
inline constexpr int32_t kBottomPlate = static_cast<int32_t>(Plate::Bottom);
inline constexpr int32_t kTopPlate = static_cast<int32_t>(Plate::Top);
inline constexpr Plate other_plate(Plate p) { return p == Plate::Top ? Plate::Bottom : Plate::Top; }
// "bottom" / "top" (the file format's hot_plate and cold_plate).
const char* plate_name(Plate p);
std::optional<Plate> plate_from_name(const std::string& name);

// One periodic coordinate: x - L round(x / L), the component of a minimum-image displacement.
double minimum_image(double delta, double length);
// One periodic coordinate moved into [lo, lo + length).
double wrap_coordinate(double x, double lo, double length);

struct Domain {
  enum class Shape { Cylinder, Box };
  Shape shape = Shape::Box;
  double center_x = 0, center_y = 0, radius = 0;     // cylinder
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // box
  // Plate planes; with a periodic z axis the box bounds along z (there are no plates).
  double z_bottom = 0, z_top = 0;
  std::array<bool, 3> periodic_axes{false, false, false};  // x, y, z; only a box is periodic
  Plate hot_plate = Plate::Top;  // the other plate is the cold one

  static Domain cylinder(double cx, double cy, double radius, double z_bottom, double z_top);
  static Domain box(double x_min, double x_max, double y_min, double y_max, double z_bottom, double z_top);
  // x and y periodic, plates at z_bottom and z_top (LIGGGHTS `boundary p p f`).
  static Domain laterally_periodic_box(double x_min, double x_max, double y_min, double y_max, double z_bottom,
                                       double z_top);
  // x, y and z periodic: a bulk cell without plates.
  static Domain periodic_box(double x_min, double x_max, double y_min, double y_max, double z_min, double z_max);

  bool is_cylinder() const { return shape == Shape::Cylinder; }
  bool periodic(int axis) const { return periodic_axes[axis]; }
  bool any_periodic() const { return periodic_axes[0] || periodic_axes[1] || periodic_axes[2]; }
  // Plates (thermal boundary and walls) exist unless z is periodic.
  bool has_plates() const { return !periodic_axes[2]; }
  // Axis-aligned bounds (a cylinder's bounding box) and edge lengths.
  Vec3 lower() const;
  Vec3 upper() const;
  Vec3 lengths() const;
  // Centre of the cross-section (the cylinder axis or the box middle).
  double axis_x() const;
  double axis_y() const;
  double height() const { return z_top - z_bottom; }
  double cross_section() const;  // m^2
  // Cross-section of the region at least `margin` from the lateral walls (periodic axes keep
  // their full length).
  double inner_cross_section(double margin) const;
  double volume() const { return cross_section() * height(); }
  // Distance from a centre to the lateral wall (positive inside); infinite when no lateral
  // axis is walled.
  double lateral_clearance(const Vec3& p) const;
  // Distance from a centre to the nearest wall or plate (infinite when every axis is periodic).
  double wall_clearance(const Vec3& p) const;
  // Whether x lies within the walls and plates, allowing `tolerance` (m) beyond them.
  bool contains(const Vec3& x, double tolerance) const;
  // Largest distance from the axis to the lateral boundary: cylinder radius, box half-diagonal.
  double lateral_circumradius() const;

  // p_j - p_i, by the minimum image along periodic axes: each such component lies in
  // [-L/2, L/2] (a component of exactly L/2 maps to -L/2 for p_j - p_i and back for p_i - p_j).
  Vec3 displacement(const Vec3& p_i, const Vec3& p_j) const {  // inline: every neighbour query's inner loop
    Vec3 d = {p_j[0] - p_i[0], p_j[1] - p_i[1], p_j[2] - p_i[2]};
    if (!any_periodic()) return d;
    const Vec3 len = lengths();
    for (int k = 0; k < 3; ++k)
      if (periodic(k)) d[k] = minimum_image(d[k], len[k]);
    return d;
  }
  double distance(const Vec3& p_i, const Vec3& p_j) const;
  // p moved by whole box lengths into [min, max) along periodic axes; walled axes unchanged.
  Vec3 wrap(const Vec3& p) const;

  // "cylinder", "box" or "periodic-box" (the file format's container kind).
  std::string kind_name() const;
  // Short human description, e.g. "cylinder R=20 mm", "box 25x25 mm", "periodic-box 5x5x5 mm (xyz)".
  std::string describe() const;
};

}  // namespace gk
