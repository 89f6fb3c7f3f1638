// The per-grain fields of STRUCTURE.h5 come from one table (kStructureFields): the file, its XDMF,
// the reader and `structure map --field` each hold exactly its fields, by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <variant>

#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/lattice.hpp"
#include "gk/provenance.hpp"
#include "gk/statistics.hpp"
#include "gk/structure.hpp"
#include "gk/structure_io.hpp"
#include "gk/xdmf.hpp"

namespace {

std::string tmp(const std::string& name) { return ::testing::TempDir() + "gk_structure_fields_" + name; }

struct Written {
  gk::Snapshot snap;
  gk::StructureResult result;
  std::string path;
};

Written write_sc(const std::string& name) {
  gk::LatticeSpec spec;
  spec.nx = spec.ny = 4;
  spec.nz = 6;
  Written w{gk::make_lattice(spec), {}, tmp(name)};
  w.result = gk::analyse_structure(w.snap);
  gk::write_structure(w.path, w.snap, w.result, gk::make_provenance("test", ""), "packing.h5", "0");
  return w;
}

// The values the writer was given for a field, as doubles.
std::vector<double> given(const Written& w, const gk::StructureField& f) {
  return std::visit(
      [&](const auto& c) -> std::vector<double> {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, gk::GrainRadius>) return w.snap.radius;
        else if constexpr (std::is_same_v<C, gk::ByteColumn>) return gk::as_doubles(w.result.grains.*(c.member));
        else return gk::as_doubles(w.result.grains.*c);
      },
      f.column);
}

std::string text_of(const std::string& path) {
  std::stringstream ss;
  ss << std::ifstream(path).rdbuf();
  return ss.str();
}

}  // namespace

TEST(StructureFields, NamesAreUniqueAndNameTheReaderFields) {
  std::set<std::string> names;
  for (const auto& f : gk::kStructureFields) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  std::vector<std::string> listed = gk::structure_field_names();
  EXPECT_EQ(std::set<std::string>(listed.begin(), listed.end()), names);
  EXPECT_EQ(listed.size(), names.size());
}

TEST(StructureFields, FileXdmfAndReaderHoldExactlyTheTable) {
  const Written w = write_sc("table.h5");
  {
    gk::h5::Handle file = gk::h5::open_read(w.path);
    gk::h5::Handle grains = gk::h5::open_group(file.id(), "grains");
    std::set<std::string> expected{"id", "position"};
    for (const auto& f : gk::kStructureFields) expected.insert(f.name);
    const auto children = gk::h5::list_children(grains.id());
    EXPECT_EQ(std::set<std::string>(children.begin(), children.end()), expected);
    for (const auto& f : gk::kStructureFields) {
      gk::h5::Handle d(H5Dopen2(grains.id(), f.name, H5P_DEFAULT), H5Dclose);
      ASSERT_TRUE(d.valid()) << f.name;
      EXPECT_EQ(gk::h5::get_string(d.id(), "unit").value_or(""), f.unit) << f.name;
      gk::h5::Handle t(H5Dget_type(d.id()), H5Tclose);
      const size_t bytes = std::holds_alternative<gk::CountColumn>(f.column)  ? 4
                           : std::holds_alternative<gk::ByteColumn>(f.column) ? 1
                                                                               : 8;
      EXPECT_EQ(H5Tget_size(t.id()), bytes) << f.name;
      EXPECT_EQ(H5Tget_class(t.id()), bytes == 8 ? H5T_FLOAT : H5T_INTEGER) << f.name;
    }
  }
  const std::string xdmf = text_of(gk::xdmf_path_for(w.path));
  size_t attributes = 0;
  for (size_t at = xdmf.find("<Attribute "); at != std::string::npos; at = xdmf.find("<Attribute ", at + 1)) ++attributes;
  EXPECT_EQ(attributes, std::size(gk::kStructureFields));
  for (const auto& f : gk::kStructureFields) {
    const std::string type = std::holds_alternative<gk::CountColumn>(f.column)  ? "NumberType=\"Int\" Precision=\"4\""
                             : std::holds_alternative<gk::ByteColumn>(f.column) ? "NumberType=\"UChar\" Precision=\"1\""
                                                                                 : "NumberType=\"Float\" Precision=\"8\"";
    const size_t at = xdmf.find(std::string("<Attribute Name=\"") + f.name + "\"");
    ASSERT_NE(at, std::string::npos) << f.name;
    EXPECT_NE(xdmf.substr(at, xdmf.find("</Attribute>", at) - at).find(type), std::string::npos) << f.name;
  }
  const gk::StructureFile sf = gk::read_structure(w.path);
  for (const auto& f : gk::kStructureFields) {
    const std::vector<double> read = gk::structure_field(sf, f.name), want = given(w, f);
    ASSERT_EQ(read.size(), want.size()) << f.name;
    for (size_t i = 0; i < want.size(); ++i)  // NaN (unbounded cells) read back as NaN
      EXPECT_TRUE(read[i] == want[i] || (std::isnan(read[i]) && std::isnan(want[i]))) << f.name << " " << i;
  }
  EXPECT_TRUE(gk::structure_field(sf, "nonsense").empty());
}

// A field of the wrong length is refused naming that field (issue 21; it said "/grains").
TEST(StructureFields, WrongLengthNamesTheField) {
  for (const auto& f : gk::kStructureFields) {
    const Written w = write_sc("short.h5");
    {
      gk::h5::Handle file(H5Fopen(w.path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
      gk::h5::Handle grains = gk::h5::open_group(file.id(), "grains");
      ASSERT_GE(H5Ldelete(grains.id(), f.name, H5P_DEFAULT), 0);
      std::vector<double> v = given(w, f);
      v.pop_back();
      std::visit(
          [&](const auto& c) {
            using C = std::decay_t<decltype(c)>;
            if constexpr (std::is_same_v<C, gk::CountColumn>) gk::h5::write(grains.id(), f.name, std::vector<int32_t>(v.begin(), v.end()));
            else if constexpr (std::is_same_v<C, gk::ByteColumn>) gk::h5::write(grains.id(), f.name, std::vector<uint8_t>(v.begin(), v.end()));
            else gk::h5::write(grains.id(), f.name, v);
          },
          f.column);
    }
    try {
      gk::read_structure(w.path);
      ADD_FAILURE() << f.name << ": a short field was read";
    } catch (const gk::InputError& e) {
      EXPECT_EQ(e.field(), std::string("/grains/") + f.name) << e.what();
    }
  }
}
