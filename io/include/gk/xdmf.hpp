#pragma once
// XDMF (v3) descriptions of per-grain HDF5 datasets, so ParaView opens grains with fields.
#include <string>
#include <vector>

namespace gk {

struct XdmfField {
  std::string name;
  std::string h5_path;     // dataset path inside the HDF5 file
  int components = 1;      // 1 = scalar, 3 = vector
  std::string number_type = "Float";  // Float | Int | UInt | Char
  int precision = 8;
};

struct XdmfGrid {
  std::string name;
  size_t count = 0;
  std::string position_path;  // N x 3 dataset
  double time = 0;
  std::vector<XdmfField> fields;
};

// Writes (atomically) an XDMF file referencing `h5_file_name` (relative to the XDMF file).
void write_xdmf(const std::string& xdmf_path, const std::string& h5_file_name,
                const std::vector<XdmfGrid>& grids);
// foo/bar.h5 -> foo/bar.xdmf
std::string xdmf_path_for(const std::string& h5_path);
std::string file_name_of(const std::string& path);

}  // namespace gk
