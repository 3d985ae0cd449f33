#pragma once
#include <string>
#include <vector>

namespace interlock::gridgen {
// The gridgen command: parses arguments, generates, writes. Returns the exit code; prints one
// line on error. main() only calls this.
int run_cli(int argc, char** argv);
} // namespace interlock::gridgen
