#include <iostream>

#include "cli_util.h"
#include "commands.h"

namespace plantkit {
namespace cli {

// Placeholder until the subcommand lands; says so instead of pretending.
int RunDemo(int argc, char** argv) {
  (void)argc;
  (void)argv;
  std::cerr << "plantkit demo: not implemented yet\n";
  return kExitFailure;
}

}  // namespace cli
}  // namespace plantkit
