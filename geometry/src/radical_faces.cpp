#include "gk/radical_faces.hpp"

#include "gk/voronoi_periodic.hpp"

namespace gk {

PowerCells snapshot_radical_cells(const Snapshot& s, double image_depth_diameters, bool record_faces) {
  // A periodic axis has no wall: its cells close through periodic copies, not mirrors.
  const Container& c = s.container;
  if (!c.any_periodic()) return radical_cells(s, image_depth_diameters, record_faces);
  return periodic_radical_cells(
      s.position, s.radius,
      PeriodicBox{{c.x_min, c.y_min, c.z_bottom}, {c.x_max, c.y_max, c.z_top}, c.periodic_axes},
      image_depth_diameters, PeriodicRoute::Auto, record_faces);
}

}  // namespace gk
