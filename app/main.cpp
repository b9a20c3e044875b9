// The rockdem command line (app/command_line.cpp).
#include "app/commands.hpp"

int main(int argc, char** argv) {
  return rockdem::app::run_command_line(argc, argv);
}
