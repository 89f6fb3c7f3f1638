#include "gk/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

namespace gk {

AtomicOutput::AtomicOutput(std::string final_path) : final_(std::move(final_path)) {
  temp_ = final_ + ".tmp." + std::to_string(::getpid());
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicOutput::commit() {
  if (std::rename(temp_.c_str(), final_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + temp_ + " to " + final_);
  committed_ = true;
}

void write_text_atomic(const std::string& path, const std::string& text) {
  AtomicOutput out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    if (!f) throw std::runtime_error("cannot open " + out.temp_path() + " for writing");
    f << text;
    f.flush();
    if (!f) throw std::runtime_error("write failed: " + out.temp_path());
  }
  out.commit();
}

}  // namespace gk
