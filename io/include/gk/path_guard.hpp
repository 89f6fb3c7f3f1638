#pragma once
// Refuses, before any work, a command whose outputs would overwrite one of its inputs or each
// other. Files are compared by identity (device and inode after resolving symlinks); a path that
// does not exist yet compares by its resolved parent directory and its name.
#include <string>
#include <vector>

namespace gk {

struct NamedPath {
  std::string role;  // how the user named it: "--out", "packing", "--json", "XDMF beside --out"
  std::string path;  // empty = not used (skipped)
};

// Throws gk::InputError naming both roles when an output is the same file as an input or as
// another output, or when an output is an existing directory.
void check_output_paths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

// Outputs are written at the end: a missing directory must stop the run before the work. Throws
// gk::InputError naming `path` and `option` when the directory `path` goes into does not exist.
void require_parent_dir(const std::string& path, const std::string& option);

// foo/bar.h5 -> foo/bar + suffix (".json", ".xdmf", ".run.json"): the one rule for sidecar names.
std::string sibling_path(const std::string& path, const std::string& suffix);

}  // namespace gk
