#include "gk/path_guard.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <optional>
#include <tuple>

#include "gk/error.hpp"

namespace fs = std::filesystem;

namespace gk {

namespace {

// What a path names on disk: (device, inode) of the file, or of its parent plus its name.
struct FileKey {
  dev_t dev = 0;
  ino_t ino = 0;
  std::string name;  // empty when the file exists
  bool operator==(const FileKey& o) const { return std::tie(dev, ino, name) == std::tie(o.dev, o.ino, o.name); }
};

std::optional<FileKey> stat_key(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return std::nullopt;  // stat follows symlinks
  return FileKey{st.st_dev, st.st_ino, {}};
}

FileKey key_of(const NamedPath& np, bool* is_directory) {
  const fs::path p(np.path);
  if (auto k = stat_key(p)) {
    std::error_code ec;
    if (is_directory) *is_directory = fs::is_directory(p, ec);
    return *k;
  }
  if (is_directory) *is_directory = false;
  // Not there yet (or a dangling symlink): its resolved parent and its name.
  std::error_code ec;
  fs::path target = p;
  if (fs::is_symlink(fs::symlink_status(p, ec))) {
    const fs::path link = fs::read_symlink(p, ec);
    target = link.is_absolute() ? link : p.parent_path() / link;
  }
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (auto k = stat_key(parent)) return FileKey{k->dev, k->ino, target.filename().string()};
  // The parent does not exist either: compare the lexically normalised absolute path.
  return FileKey{0, 0, fs::absolute(target, ec).lexically_normal().string()};
}

}  // namespace

void check_output_paths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  std::vector<std::pair<const NamedPath*, FileKey>> in_keys, out_keys;
  for (const auto& i : inputs)
    if (!i.path.empty()) in_keys.emplace_back(&i, key_of(i, nullptr));
  for (const auto& o : outputs) {
    if (o.path.empty()) continue;
    bool dir = false;
    FileKey k = key_of(o, &dir);
    if (dir)
      throw InputError(o.path, o.role, "is a directory, not a file", "name a file to write");
    for (const auto& [in, ik] : in_keys)
      if (ik == k)
        throw InputError(o.path, o.role, "is the same file as the " + in->role + " " + in->path,
                         "write the " + o.role + " output to a new file");
    for (const auto& [other, ok] : out_keys)
      if (ok == k)
        throw InputError(o.path, o.role, "is the same file as the " + other->role + " output " + other->path,
                         "give each output its own file");
    out_keys.emplace_back(&o, std::move(k));
  }
}

std::string sibling_path(const std::string& path, const std::string& suffix) {
  const fs::path p(path);
  return (p.parent_path() / p.stem()).string() + suffix;
}

void require_parent_dir(const std::string& path, const std::string& option) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw InputError(path, option, "directory " + parent.string() + " does not exist", "create it first");
}

}  // namespace gk
