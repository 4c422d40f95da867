#include "common/test_util.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>

namespace plantkit {
namespace testing {

std::string DataPath(const std::string& relative) {
  return std::string(PLANTKIT_TEST_DATA_DIR) + "/" + relative;
}

std::string TempDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PLANTKIT_BINARY_DIR) / "test_tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

CommandResult ValidateGltf(const std::string& path) {
#if defined(PLANTKIT_NODE) && defined(PLANTKIT_GLTF_VALIDATOR)
  return RunCommand(std::string("'") + PLANTKIT_NODE + "' '" +
                    PLANTKIT_GLTF_VALIDATOR + "' '" + path + "'");
#else
  CommandResult r;
  r.exit_code = 127;
  r.output = "gltf-validator is not installed (run scripts/install_deps.sh)";
  return r;
#endif
}

std::string PlantkitExecutable() {
  return std::string(PLANTKIT_BINARY_DIR) + "/apps/plantkit";
}

}  // namespace testing
}  // namespace plantkit
