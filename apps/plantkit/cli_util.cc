#include "cli_util.h"

#include <iostream>

namespace plantkit {
namespace cli {

bool ParseArgs(CLI::App& app, int argc, char** argv, int* exit_code) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    *exit_code = app.exit(e);
    return false;
  } catch (const CLI::CallForAllHelp& e) {
    *exit_code = app.exit(e);
    return false;
  } catch (const CLI::ParseError& e) {
    std::cerr << "plantkit " << app.get_name() << ": " << e.what() << "\n"
              << "Run 'plantkit " << app.get_name() << " --help' for usage.\n";
    *exit_code = kExitBadInput;
    return false;
  }
  return true;
}

int Fail(const std::string& command, const Status& status) {
  if (status.ok()) return kExitOk;
  std::cerr << "plantkit " << command << ": " << status.message() << "\n";
  switch (status.code()) {
    case StatusCode::kInvalidInput:
    case StatusCode::kNotFound:
      return kExitBadInput;
    default:
      return kExitFailure;
  }
}

}  // namespace cli
}  // namespace plantkit
