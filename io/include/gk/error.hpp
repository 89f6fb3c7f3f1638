#pragma once
// One error type for bad input: the message names the file, the field and the fix.
#include <stdexcept>
#include <string>

namespace gk {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& problem,
             const std::string& fix = "")
      : std::runtime_error(compose(file, field, problem, fix)),
        file_(file), field_(field), problem_(problem), fix_(fix) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  // The same error attributed to `file` (for errors found by code that never saw the path).
  InputError in_file(const std::string& file) const { return {file, field_, problem_, fix_}; }

 private:
  static std::string compose(const std::string& file, const std::string& field,
                             const std::string& problem, const std::string& fix) {
    std::string m = file.empty() ? std::string("input") : file;
    if (!field.empty()) m += ": " + field;
    m += ": " + problem;
    if (!fix.empty()) m += " (fix: " + fix + ")";
    return m;
  }
  std::string file_, field_, problem_, fix_;
};

}  // namespace gk
