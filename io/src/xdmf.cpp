#include "gk/xdmf.hpp"

#include <sstream>

#include "gk/atomic_file.hpp"
#include "gk/path_guard.hpp"

namespace gk {

std::string xdmf_path_for(const std::string& h5_path) { return sibling_path(h5_path, ".xdmf"); }

std::string file_name_of(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void write_xdmf(const std::string& xdmf_path, const std::string& h5_file_name,
                const std::vector<XdmfGrid>& grids) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
  const bool series = grids.size() > 1;
  if (series) x << "<Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& g : grids) {
    x << " <Grid Name=\"" << g.name << "\" GridType=\"Uniform\">\n";
    if (series) x << "  <Time Value=\"" << g.time << "\"/>\n";
    x << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << g.count << "\"/>\n";
    x << "  <Geometry GeometryType=\"XYZ\">\n   <DataItem Dimensions=\"" << g.count
      << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_file_name << ":"
      << g.position_path << "</DataItem>\n  </Geometry>\n";
    for (const auto& f : g.fields) {
      x << "  <Attribute Name=\"" << f.name << "\" AttributeType=\""
        << (f.components == 3 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n"
        << "   <DataItem Dimensions=\"" << g.count;
      if (f.components > 1) x << " " << f.components;
      x << "\" NumberType=\"" << f.number_type << "\" Precision=\"" << f.precision
        << "\" Format=\"HDF\">" << h5_file_name << ":" << f.h5_path << "</DataItem>\n"
        << "  </Attribute>\n";
    }
    x << " </Grid>\n";
  }
  if (series) x << "</Grid>\n";
  x << "</Domain>\n</Xdmf>\n";
  write_text_atomic(xdmf_path, x.str());
}

}  // namespace gk
