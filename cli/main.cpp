// formica: check, run, picture and report robot behaviours written as diagram files.
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return formica::cli::run_command_line(args, std::cout, std::cerr);
}
