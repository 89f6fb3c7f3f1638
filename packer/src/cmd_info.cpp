// packer info: describe a packing file.
#include <memory>

#include "packer_cli.hpp"

namespace gk::packer {

CommandRun add_info(CLI::App& info) {
  auto file = std::make_shared<std::string>();
  info.add_option("file", *file)->required();
  return [file](int, char**) {
    print_summary(*file, read_packing(*file));
    return 0;
  };
}

}  // namespace gk::packer
