#include "fem_common.hpp"

#include <getfem/getfem_import.h>
#include <getfem/bgeot_geometric_trans.h>
#include <getfem/getfem_mesh.h>

#include <algorithm>
#include <cmath>
#include <gmsh.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <fmt/core.h>

namespace gk::fem {

std::unique_lock<std::mutex> gmsh_session() {
  static std::mutex m;
  std::unique_lock<std::mutex> lock(m);
  static bool initialised = [] {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 1);
    return true;
  }();
  (void)initialised;
  return lock;
}

GeneratedMesh write_and_clear(int dim, const std::string& path) {
  GeneratedMesh out;
  std::vector<std::size_t> node_tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, false, false);
  out.nodes = node_tags.size();
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elem_tags, elem_nodes;
  gmsh::model::mesh::getElements(types, elem_tags, elem_nodes, dim, -1);
  for (const auto& t : elem_tags) out.elements += t.size();
  gmsh::write(path);
  gmsh::clear();
  return out;
}

TemporaryMeshFile::TemporaryMeshFile(const std::string& stem) {
  static std::atomic<int> counter{0};
  path = (std::filesystem::temp_directory_path() / fmt::format("{}_{}_{}.msh", stem, getpid(), counter++)).string();
}

TemporaryMeshFile::~TemporaryMeshFile() {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

void import_gmsh(const std::string& path, getfem::mesh& m, size_t nodes_per_element, const std::string& what) {
  std::map<std::string, size_t> regions;
  getfem::import_mesh_gmsh(path, m, regions);
  for (dal::bv_visitor cv(m.convex_index()); !cv.finished(); ++cv)
    if (m.trans_of_convex(cv)->nb_points() != nodes_per_element)
      throw std::runtime_error(fmt::format("{}: element {} does not have {} nodes", what, size_t(cv), nodes_per_element));
}

double jacobian_ratio(const getfem::mesh& m, size_t cv, const std::vector<bgeot::base_node>& refs) {
  bgeot::pgeometric_trans pgt = m.trans_of_convex(cv);
  bgeot::base_matrix G;
  bgeot::vectors_to_base_matrix(G, m.points_of_convex(cv));
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& x : refs) {
    bgeot::geotrans_interpolation_context ctx(pgt, x, G);
    const bgeot::base_matrix& K = ctx.K();
    const double det = K.nrows() == 2 ? K(0, 0) * K(1, 1) - K(0, 1) * K(1, 0)
                                      : K(0, 0) * (K(1, 1) * K(2, 2) - K(1, 2) * K(2, 1)) -
                                            K(0, 1) * (K(1, 0) * K(2, 2) - K(1, 2) * K(2, 0)) +
                                            K(0, 2) * (K(1, 0) * K(2, 1) - K(1, 1) * K(2, 0));
    lo = std::min(lo, det);
    hi = std::max(hi, det);
  }
  if (lo > 0) return lo / hi;
  if (hi < 0) return hi / lo;  // clockwise element: the same test on |det J|
  return -1.0;
}

}  // namespace gk::fem
