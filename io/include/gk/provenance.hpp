#pragma once
#include <string>

#include "gk/packing.hpp"

namespace gk {

const char* git_revision();     // generated at build time
const char* project_version();
std::string now_utc_iso();
std::string tool_versions();    // this project, HDF5, CHOLMOD/hypre where linked, compiler
// Provenance for a file made now by `generator` from `config_text`.
Provenance make_provenance(const std::string& generator, const std::string& config_text,
                           int64_t seed = 0);

}  // namespace gk
