#include "gk/provenance.hpp"

#include <hdf5.h>

#include <ctime>

namespace gk {

std::string now_utc_iso() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string tool_versions() {
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  return std::string("granular-keff ") + project_version() + "; HDF5 " + std::to_string(maj) +
         "." + std::to_string(min) + "." + std::to_string(rel) + "; " + "g++ " + __VERSION__;
}

Provenance make_provenance(const std::string& generator, const std::string& config_text,
                           int64_t seed) {
  Provenance p;
  p.generator = generator;
  p.config_text = config_text;
  p.seed = seed;
  p.tool_versions = tool_versions();
  p.git_revision = git_revision();
  p.created = now_utc_iso();
  return p;
}

}  // namespace gk
