#pragma once
// What the unit (2-D axisymmetric) and the cell (3-D) FEM share: gmsh's one global session, the
// element count of the mesh just generated, and the mesh file a solve reads.
#include <cstddef>
#include <mutex>
#include <string>

#include <vector>

#include <getfem/bgeot_small_vector.h>

namespace getfem {
class mesh;
}

namespace gk::fem {

// gmsh has one global state: initialised once per process, one model at a time. Hold the lock
// while building, meshing and writing a model.
std::unique_lock<std::mutex> gmsh_session();

struct GeneratedMesh {
  size_t nodes = 0, elements = 0;  // elements of dimension `dim`
};
// Counts the current gmsh model's mesh, writes it to `path` (format as set) and clears the model.
GeneratedMesh write_and_clear(int dim, const std::string& path);

// A temporary mesh file name, unique in this process and removed when the object goes.
struct TemporaryMeshFile {
  explicit TemporaryMeshFile(const std::string& stem);
  ~TemporaryMeshFile();
  TemporaryMeshFile(const TemporaryMeshFile&) = delete;
  TemporaryMeshFile& operator=(const TemporaryMeshFile&) = delete;
  std::string path;
};

// GetFEM's import of a gmsh 2.2 file; throws std::runtime_error naming `what` unless every
// element has `nodes_per_element` nodes (the curved P2 element expected).
void import_gmsh(const std::string& path, getfem::mesh& m, size_t nodes_per_element, const std::string& what);

// det J of element `cv`'s map at the reference points `refs` (the assembly's integration
// points and the centroid): min / max when all share one sign (> 0: valid), -1 when det J
// changes sign or vanishes there (the curved element folds). 2-D and 3-D elements.
double jacobian_ratio(const getfem::mesh& m, size_t cv, const std::vector<bgeot::base_node>& refs);

}  // namespace gk::fem
