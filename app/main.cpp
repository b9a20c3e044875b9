// The rockdem command line (app/command_line.cpp).
#include "app/commands.hpp"

int main(int argc, char** argv) {
  rockdem::app::set_up_process();
  return rockdem::app::run_command_line(argc, argv);
}
