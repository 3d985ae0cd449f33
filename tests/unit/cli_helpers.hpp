#pragma once
// Running a tool from its command line in tests: exit code, stdout, stderr.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

struct Run {
  int code;
  std::string out, err;
};

// One scratch folder per process: ctest runs the test cases in parallel processes.
inline std::filesystem::path cli_dir() {
  const auto d = std::filesystem::temp_directory_path() /
                 ("interlock_cli_tests_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline Run run_tool(const std::string& exe, const std::string& args) {
  static int n = 0;
  const auto o = cli_dir() / ("out" + std::to_string(++n));
  const auto e = cli_dir() / ("err" + std::to_string(n));
  const std::string cmd = exe + " " + args + " >" + o.string() + " 2>" + e.string() + " </dev/null";
  const int st = std::system(cmd.c_str());
  return Run{WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
}

inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s)
    n += c == '\n';
  return n;
}
