#include "interlock/gridgen/cli.hpp"

int main(int argc, char** argv) { return interlock::gridgen::run_cli(argc, argv); }
