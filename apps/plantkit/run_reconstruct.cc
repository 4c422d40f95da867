#include <iostream>

#include "cli_util.h"
#include "commands.h"

namespace plantkit {
namespace cli {

// Placeholder until the subcommand lands; says so instead of pretending.
int RunReconstruct(int argc, char** argv) {
  (void)argc;
  (void)argv;
  std::cerr << "plantkit reconstruct: not implemented yet\n";
  return kExitFailure;
}

}  // namespace cli
}  // namespace plantkit
