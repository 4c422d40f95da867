#ifndef PLANTKIT_TESTS_COMMON_TEST_UTIL_H_
#define PLANTKIT_TESTS_COMMON_TEST_UTIL_H_

#include <string>

namespace plantkit {
namespace testing {

/// Absolute path of a fixture under tests/data.
std::string DataPath(const std::string& relative);
/// A fresh empty directory for this test (under the build tree), removed at the
/// next call with the same name.
std::string TempDir(const std::string& name);

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr interleaved
};
/// Runs a shell command and captures its output.
CommandResult RunCommand(const std::string& command);

/// Runs the Khronos glTF-Validator on a .glb or .gltf file. exit_code 0 means 0
/// errors; the output holds the validator's summary and messages. The test
/// fails (not skips) when the validator is not installed: every GLB a test
/// writes must be validated.
CommandResult ValidateGltf(const std::string& path);

/// The plantkit executable (for end-to-end tests in tests/apps).
std::string PlantkitExecutable();

}  // namespace testing
}  // namespace plantkit

#endif  // PLANTKIT_TESTS_COMMON_TEST_UTIL_H_
