#include "interlock/clumpgen/cli.hpp"

int main(int argc, char** argv) { return interlock::clumpgen::run_cli(argc, argv); }
