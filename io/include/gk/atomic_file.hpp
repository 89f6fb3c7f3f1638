#pragma once
// Outputs are written to a temporary sibling and renamed into place on commit(), so a crash
// or an exception never leaves a half-written file under the final name.
#include <string>

namespace gk {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string final_path);
  ~AtomicOutput();  // removes the temporary unless committed
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  void commit();

 private:
  std::string final_, temp_;
  bool committed_ = false;
};

// Writes text atomically (XDMF, CSV, JSON).
void write_text_atomic(const std::string& path, const std::string& text);

}  // namespace gk
