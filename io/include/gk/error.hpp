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
  const std::string& problem() const { return problem_; }
  const std::string& fix() const { return fix_; }
  // The same error attributed to `file` (for errors found by code that never saw the path).
  InputError in_file(const std::string& file) const { return {file, field_, problem_, fix_}; }
  // The same error with `fix` when it names none (a reader's generic advice).
  InputError or_fix(const std::string& fix) const { return {file_, field_, problem_, fix_.empty() ? fix : fix_}; }

 private:
  static std::string compose(const std::string& file, const std::string& field,
                             const std::string& problem, const std::string& fix) {
    std::string m = file.empty() ? std::string("input") : file;
    if (!field.empty()) m += ": " + field;
    m += ": " + problem;
    if (!fix.empty()) m += " (fix: " + fix + ")";
    return printable(m);
  }

 public:
  // Messages echo names and values from damaged files: bytes that are not UTF-8, and control
  // characters, are written as \xNN so a terminal or a log never receives them raw.
  static std::string printable(const std::string& s) {
    static const char* hex = "0123456789abcdef";
    std::string out;
    out.reserve(s.size());
    auto escape = [&](unsigned char c) { out += "\\x"; out += hex[c >> 4]; out += hex[c & 15]; };
    for (size_t i = 0; i < s.size();) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
      bool ok = len > 0 && i + len <= s.size();
      for (size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
      if (ok && len == 2) ok = c >= 0xc2;  // overlong
      if (ok && len == 3) {
        const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
        ok = !(c == 0xe0 && c1 < 0xa0) && !(c == 0xed && c1 >= 0xa0);  // overlong, surrogates
      }
      if (ok && len == 4) {
        const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
        ok = c <= 0xf4 && !(c == 0xf0 && c1 < 0x90) && !(c == 0xf4 && c1 >= 0x90);
      }
      if (!ok || (len == 1 && (c < 0x20 || c == 0x7f))) {
        escape(c);
        ++i;
      } else {
        out.append(s, i, len);
        i += len;
      }
    }
    return out;
  }

 private:
  std::string file_, field_, problem_, fix_;
};

}  // namespace gk
