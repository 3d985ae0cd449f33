#pragma once
namespace interlock::clumpgen {
int run_cli(int argc, char** argv); // the clumpgen command; main() only calls this
} // namespace interlock::clumpgen
