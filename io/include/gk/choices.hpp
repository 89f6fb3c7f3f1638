#pragma once
// One table per option family whose values are names (solver.name, model.cylinders, ...): the
// name, the enum it parses to and a line of description. The config reader, `--help` and the
// docs test read the same rows, so a name is spelled once (issue 21: one registry).
#include <string>
#include <utility>
#include <vector>

#include "gk/error.hpp"

namespace gk {

template <class E>
struct Choice {
  const char* name;
  E value;
  const char* description;
};

// The names of one family, without its enum: for --help, the docs test and messages.
struct ChoiceFamily {
  std::string key;  // "solver.name"
  std::vector<std::string> names, descriptions;
  std::string other;  // a value that is no name, e.g. "a number in (0, 2]"; empty if none
  std::string help() const {  // "a | b | c"
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : " | ") + n;
    return other.empty() ? out : out + " | " + other;
  }
  std::string described() const {  // "a (what a is) | b (what b is)"
    std::string out;
    for (size_t k = 0; k < names.size(); ++k) out += (k == 0 ? "" : " | ") + names[k] + " (" + descriptions[k] + ")";
    return other.empty() ? out : out + " | " + other;
  }
  std::string listed() const {  // "a, b or c"
    std::vector<std::string> all = names;
    if (!other.empty()) all.push_back(other);
    std::string out;
    for (size_t k = 0; k < all.size(); ++k) out += (k == 0 ? "" : k + 1 == all.size() ? " or " : ", ") + all[k];
    return out;
  }
};

template <class E>
class Choices {
 public:
  Choices(const char* key, std::vector<Choice<E>> rows, const char* other = "")
      : key_(key), rows_(std::move(rows)), other_(other) {}

  const char* key() const { return key_; }
  const std::vector<Choice<E>>& rows() const { return rows_; }
  const Choice<E>* find(const std::string& name) const {
    for (const Choice<E>& r : rows_)
      if (name == r.name) return &r;
    return nullptr;
  }
  // `word` as written in `file`; an unknown one is an InputError naming the key and every name.
  E parse(const std::string& word, const std::string& file) const {
    if (const Choice<E>* r = find(word)) return r->value;
    throw InputError(file, key_, "unknown value '" + word + "'", "use " + family().listed());
  }
  const char* name(E value) const {
    for (const Choice<E>& r : rows_)
      if (r.value == value) return r.name;
    return "?";
  }
  const Choice<E>& row(E value) const {
    for (const Choice<E>& r : rows_)
      if (r.value == value) return r;
    return rows_.front();
  }
  ChoiceFamily family() const {
    ChoiceFamily f{key_, {}, {}, other_};
    for (const Choice<E>& r : rows_) {
      f.names.emplace_back(r.name);
      f.descriptions.emplace_back(r.description);
    }
    return f;
  }

 private:
  const char* key_;
  std::vector<Choice<E>> rows_;
  const char* other_;
};

// The Choices of a table whose rows hold more (a factory): each row's `choice` member.
template <class E, class Rows>
Choices<E> choices_of(const char* key, const Rows& rows) {
  std::vector<Choice<E>> out;
  for (const auto& r : rows) out.push_back(r.choice);
  return Choices<E>(key, std::move(out));
}

}  // namespace gk
