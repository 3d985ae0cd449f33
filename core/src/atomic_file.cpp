#include "interlock/core/atomic_file.hpp"

#include "interlock/core/error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>

namespace interlock {

namespace {
std::string tmp_name(const std::string& target) {
  const std::filesystem::path p(target);
  const std::string name = "." + p.filename().string() + ".tmp" + std::to_string(::getpid());
  return (p.parent_path() / name).string();
}
} // namespace

void check_writable(const std::string& path, const std::string& what) {
  if (path.empty())
    fail(what, "empty output path");
  const std::filesystem::path p(path);
  if (std::filesystem::is_directory(p))
    fail(what, path, path, "is a directory, expected a file name");
  const std::string probe = tmp_name(path);
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f)
    fail(what, path, path, std::string("cannot write there: ") + std::strerror(errno));
  std::fclose(f);
  std::remove(probe.c_str());
}

AtomicPath::AtomicPath(std::string target) : target_(std::move(target)), tmp_(tmp_name(target_)) {
  check_writable(target_, "output");
}

AtomicPath::~AtomicPath() {
  if (!done_)
    std::remove(tmp_.c_str());
}

void AtomicPath::commit() {
  std::error_code ec;
  std::filesystem::rename(tmp_, target_, ec);
  if (ec)
    fail("output", target_, target_, "cannot rename into place: " + ec.message());
  done_ = true;
}

} // namespace interlock
