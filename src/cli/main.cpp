#include "src/cli/cli.hpp"

int main(int argc, char** argv) { return pumpsim::cli::run(argc, argv); }
