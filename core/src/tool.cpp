#include "interlock/core/tool.hpp"

#include <cstdio>

namespace interlock {

std::string command_line(int argc, char** argv) {
  std::string cmd;
  for (int i = 0; i < argc; ++i)
    cmd += (i ? " " : "") + std::string(argv[i]);
  return cmd;
}

int run_guarded(const std::string& tool, const bool& quiet,
                const std::function<int(std::vector<std::string>& written)>& body) {
  std::vector<std::string> written;
  try {
    const int rc = body(written);
    if (!quiet)
      for (const auto& w : written)
        std::cerr << tool << ": wrote " << w << "\n";
    return rc;
  } catch (const std::exception& e) {
    for (const auto& w : written)
      std::remove(w.c_str());
    std::cerr << tool << ": " << e.what() << "\n";
    return 1;
  }
}

} // namespace interlock
