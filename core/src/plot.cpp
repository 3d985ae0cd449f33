#include "interlock/core/plot.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"

#include <cstdio>
#include <fstream>

namespace interlock {

void render_gnuplot(const std::string& script, const std::string& png_path) {
  AtomicPath out(png_path);
  std::string text = script;
  const std::string ph = "@OUT@";
  for (size_t p = text.find(ph); p != std::string::npos; p = text.find(ph, p + 1))
    text.replace(p, ph.size(), out.tmp());
  const std::string script_path = out.tmp() + ".gp";
  {
    std::ofstream f(script_path);
    if (!f)
      fail(png_path, "cannot write the gnuplot script");
    f << text;
  }
  const std::string cmd = "gnuplot '" + script_path + "' 2>&1";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string log;
  if (pipe) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, pipe))
      log += buf;
  }
  const int rc = pipe ? ::pclose(pipe) : -1;
  std::remove(script_path.c_str());
  if (rc != 0) {
    const auto nl = log.find('\n');
    fail(png_path, "gnuplot failed (is gnuplot-nox installed?): " +
                       (log.empty() ? std::string("no output") : log.substr(0, nl)));
  }
  out.commit();
}

} // namespace interlock
