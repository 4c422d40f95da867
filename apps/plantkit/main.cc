// plantkit: one binary, one subcommand per file (see commands.h).
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "plantkit/data_formats/json_depth.h"
#include "plantkit/data_formats/output_path.h"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

// Keep sorted by name; `plantkit help` prints this table.
const Command kCommands[] = {
    {"acquire", plantkit::cli::RunAcquire,
     "digitize a plant with a Polhemus stylus into a journaled session file"},
    {"canopy", plantkit::cli::RunCanopy,
     "dress a skeleton with leaves, buds, flowers and fruits for a season"},
    {"compare", plantkit::cli::RunCompare,
     "compare two skeletons or a skeleton and a QSM cylinder table"},
    {"demo", plantkit::cli::RunDemo,
     "run the main job on the bundled digitized apple tree"},
    {"edit", plantkit::cli::RunEdit,
     "apply a JSON edit script (node, line, group, batch edits) to a skeleton"},
    {"fit", plantkit::cli::RunFit,
     "fit a law (internode length, leaf inclination) to measurements"},
    {"flower", plantkit::cli::RunFlower,
     "build a 3D flower from a floral formula or diagram description"},
    {"inflorescence", plantkit::cli::RunInflorescence,
     "build an inflorescence (raceme, umbel, cyme, ...) carrying flowers by age"},
    {"info", plantkit::cli::RunInfo,
     "summarize a plant (nodes, axes, orders, length) or a mesh"},
    {"light", plantkit::cli::RunLight,
     "light figures of a leafy plant: leaf visibility, STAR over the sky"},
    {"measure", plantkit::cli::RunMeasure,
     "extract internode lengths or leaf inclinations by rank from a plant"},
    {"mesh", plantkit::cli::RunMesh,
     "turn a skeleton into branch geometry (GLB, glTF, OBJ, PLY)"},
    {"reconstruct", plantkit::cli::RunReconstruct,
     "build a skeleton from a digitizer export, an MTG file or a point cloud"},
    {"simulate-polhemus", plantkit::cli::RunSimulatePolhemus,
     "simulate a Polhemus PATRIOT on a pseudo-terminal (tests, training)"},
    {"textures", plantkit::cli::RunTextures,
     "write a species' bark, leaf, petal and fruit images as PNG files"},
    {"validate", plantkit::cli::RunValidate,
     "compare a fitted law with measurements (Bias, MSD, RMSD, EF, CV)"},
};

void PrintUsage() {
  std::cout << "plantkit: 3D plant models from measurements of real plants\n\n"
               "Usage: plantkit <command> [options]\n\nCommands:\n";
  for (const Command& c : kCommands) {
    std::cout << "  " << c.name
              << std::string(
                     std::strlen(c.name) < 14 ? 14 - std::strlen(c.name) : 1,
                     ' ')
              << c.summary << "\n";
  }
  std::cout
      << "\nRun 'plantkit <command> --help' for the options of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "help") == 0 ||
      std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    PrintUsage();
    return argc < 2 ? 2 : 0;
  }
  // No output of a command replaces a file it read (output_path.h).
  plantkit::SetGuardInputFiles(true);
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) == 0) {
      try {
        return c.run(argc - 1, argv + 1);
      } catch (const std::bad_alloc&) {
        // An environment failure (exit 1), said in words rather than as
        // "std::bad_alloc"; the output budgets (--max-nodes, --max-triangles)
        // refuse most such requests before they allocate.
        std::cerr << "plantkit " << c.name
                  << ": out of memory (the input or the options ask for more "
                     "memory than this machine has)\n";
        return 1;
      } catch (const std::exception& e) {
        // Broken preconditions inside the library throw std::invalid_argument;
        // report (one line, no library prefix), never crash.
        std::cerr << "plantkit " << c.name << ": "
                  << plantkit::JsonErrorText(e.what()) << "\n";
        return 1;
      }
    }
  }
  std::cerr << "plantkit: unknown command '" << argv[1]
            << "'; run 'plantkit help' for the list\n";
  return 2;
}
