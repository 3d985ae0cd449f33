#pragma once
// What every command-line tool shares: the one error path (catch in the tool's run function,
// print one line, remove what this run wrote, exit non-zero), argument parsing with CLI11, and
// the command line recorded in each output's provenance.
#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace interlock {

std::string command_line(int argc, char** argv);

// Runs `body`, which appends each file it completes to `written`. On any exception the files
// are removed, "tool: message" is printed as one line and 1 is returned; otherwise body's code.
// Unless `quiet`, the written files are listed on stderr.
int run_guarded(const std::string& tool, const bool& quiet,
                const std::function<int(std::vector<std::string>& written)>& body);

// Parses; returns -1 to go on, or the exit code to return now (help, version, or a parse error
// printed as one line).
inline int parse_command_line(CLI::App& app, int argc, char** argv, const std::string& tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << tool << ": command line: " << e.what() << "\n";
    return 2;
  }
  return -1;
}

} // namespace interlock
