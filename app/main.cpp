// The rockdem command line (app/command_line.cpp).
#include "app/commands.hpp"

int main(int argc, char** argv) {
  rockdem::app::end_uncaught_exceptions_as_errors();
  return rockdem::app::run_command_line(argc, argv);
}
