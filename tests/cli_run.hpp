#pragma once
// Running the stage binaries from tests: path of a binary under GK_BIN, and its exit code
// (128 + signal when killed) with stdout and stderr together.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace gk::test {

inline std::string bin(const std::string& rel) {
  const char* b = std::getenv("GK_BIN");
  return std::string(b ? b : "build") + "/" + rel;
}

struct RunResult {
  int code;
  std::string output;
};

inline RunResult run(const std::string& cmd) {
  std::array<char, 4096> buf;
  std::string out;
  std::unique_ptr<FILE, decltype(&pclose)> p(popen((cmd + " 2>&1").c_str(), "r"), pclose);
  while (fgets(buf.data(), buf.size(), p.get())) out += buf.data();
  const int status = pclose(p.release());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

}  // namespace gk::test
