#pragma once
// Outputs are written to a temporary name beside the target and renamed when complete, so a
// failed run never leaves a partial file.
#include <string>

namespace interlock {

class AtomicPath {
public:
  explicit AtomicPath(std::string target); // throws Error if the folder is not writable
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  ~AtomicPath(); // removes the temporary file unless committed
  const std::string& tmp() const { return tmp_; }
  const std::string& target() const { return target_; }
  void commit(); // rename tmp -> target
private:
  std::string target_, tmp_;
  bool done_ = false;
};

// Throws Error naming `path` unless a file can be created there (checked before long work).
void check_writable(const std::string& path, const std::string& what);

} // namespace interlock
