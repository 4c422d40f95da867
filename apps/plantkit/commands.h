#ifndef PLANTKIT_APPS_PLANTKIT_COMMANDS_H_
#define PLANTKIT_APPS_PLANTKIT_COMMANDS_H_

// One entry point per subcommand, each in its own run_<name>.cc (COLMAP style).
// argv[0] is the subcommand name. Exit codes: 0 ok, 1 failure, 2 bad usage or
// bad input.
namespace plantkit {
namespace cli {

int RunAcquire(int argc, char** argv);
int RunCanopy(int argc, char** argv);
int RunCompare(int argc, char** argv);
int RunDemo(int argc, char** argv);
int RunEdit(int argc, char** argv);
int RunFit(int argc, char** argv);
int RunFlower(int argc, char** argv);
int RunInflorescence(int argc, char** argv);
int RunInfo(int argc, char** argv);
int RunLight(int argc, char** argv);
int RunMeasure(int argc, char** argv);
int RunMesh(int argc, char** argv);
int RunReconstruct(int argc, char** argv);
int RunSimulatePolhemus(int argc, char** argv);
int RunTextures(int argc, char** argv);
int RunValidate(int argc, char** argv);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_COMMANDS_H_
