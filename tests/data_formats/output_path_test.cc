// The safe-output and input policies (output_path.h) as every writer sees them
// through WriteFileAtomically / ReadFileToString.
#include "plantkit/data_formats/output_path.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <future>

#include "common/test_util.h"
#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

using testing::TempDir;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

Status WriteHello(const std::string& path) {
  return WriteFileAtomically(path, [](std::ostream& out) {
    out << "hello\n";
    return Status::Ok();
  });
}

TEST(OutputPathTest, EmptyRootAndDirectoryPathsAreRefused) {
  EXPECT_EQ(CheckOutputPath("").code(), StatusCode::kInvalidInput);
  EXPECT_EQ(CheckOutputPath("/").code(), StatusCode::kInvalidInput);
  const std::string dir = TempDir("out_policy_dirs");
  EXPECT_EQ(CheckOutputPath(dir + "/").code(), StatusCode::kInvalidInput);
  Status s = WriteHello(dir);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("directory"), std::string::npos) << s.message();
  struct stat st;
  ASSERT_EQ(::stat(dir.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
}

TEST(OutputPathTest, MissingOutputDirectoryIsBadInput) {
  const std::string dir = TempDir("out_policy_missing");
  Status s = WriteHello(dir + "/no/such/dir/out.csv");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.ToString();
  EXPECT_NE(s.message().find("does not exist"), std::string::npos);
}

TEST(OutputPathTest, FifoIsNeverReplaced) {
  const std::string dir = TempDir("out_policy_fifo");
  const std::string fifo = dir + "/pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Status s = WriteHello(fifo);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("FIFO"), std::string::npos) << s.message();
  EXPECT_EQ(FileKind(fifo), "FIFO");
}

TEST(OutputPathTest, DeviceIsNeverReplaced) {
  // /dev/null exists on every Linux; writing "through" the policy must not
  // replace it even as root.
  Status s = CheckOutputPath("/dev/null");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("character device"), std::string::npos);
  EXPECT_EQ(FileKind("/dev/null"), "character device");
}

TEST(OutputPathTest, SocketIsNeverReplaced) {
  const std::string dir = TempDir("out_policy_sock");
  const std::string path = dir + "/s.csv";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(path.size(), sizeof addr.sun_path);
  std::copy(path.begin(), path.end(), addr.sun_path);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_EQ(WriteHello(path).code(), StatusCode::kInvalidInput);
  EXPECT_EQ(FileKind(path), "socket");
  ::close(fd);
}

TEST(OutputPathTest, SymlinkIsWrittenThroughAndStaysALink) {
  const std::string dir = TempDir("out_policy_link");
  WriteText(dir + "/target.csv", "old\n");
  ASSERT_EQ(::symlink("target.csv", (dir + "/link.csv").c_str()), 0);
  ASSERT_TRUE(WriteHello(dir + "/link.csv").ok());
  EXPECT_EQ(FileKind(dir + "/link.csv"), "symlink");
  EXPECT_EQ(ReadText(dir + "/target.csv"), "hello\n");
  // No temporary file left beside either.
  EXPECT_EQ(testing::RunCommand("ls " + dir + " | wc -l").output, "2\n");
}

TEST(OutputPathTest, DanglingSymlinkIsRefused) {
  const std::string dir = TempDir("out_policy_dangling");
  ASSERT_EQ(::symlink("nowhere/x.csv", (dir + "/link.csv").c_str()), 0);
  EXPECT_EQ(WriteHello(dir + "/link.csv").code(), StatusCode::kInvalidInput);
  EXPECT_EQ(FileKind(dir + "/link.csv"), "symlink");
}

TEST(OutputPathTest, SymlinkToDeviceIsRefused) {
  const std::string dir = TempDir("out_policy_link_dev");
  ASSERT_EQ(::symlink("/dev/null", (dir + "/out.csv").c_str()), 0);
  Status s = WriteHello(dir + "/out.csv");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("through a symlink"), std::string::npos);
}

TEST(OutputPathTest, AFileReadAsInputIsNotOverwritten) {
  const std::string dir = TempDir("out_policy_input");
  const std::string path = dir + "/tree.mtg";
  WriteText(path, "plant\n");
  std::string text;
  // Off (the library default): a file may be read and rewritten.
  ASSERT_TRUE(ReadFileToString(path, &text).ok());
  ASSERT_FALSE(GuardInputFiles());
  EXPECT_TRUE(WriteHello(path).ok());
  WriteText(path, "plant\n");
  SetGuardInputFiles(true);  // what the command line does
  ASSERT_TRUE(ReadFileToString(path, &text).ok());
  Status s = WriteHello(path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("input"), std::string::npos);
  EXPECT_EQ(ReadText(path), "plant\n");
  // A hard link is the same file.
  ASSERT_EQ(::link(path.c_str(), (dir + "/alias.csv").c_str()), 0);
  EXPECT_EQ(WriteHello(dir + "/alias.csv").code(), StatusCode::kInvalidInput);
  ForgetInputFiles();
  EXPECT_TRUE(WriteHello(path).ok());
  SetGuardInputFiles(false);
}

TEST(OutputPathTest, ExplicitInputsAndExtensions) {
  const std::string dir = TempDir("out_policy_ext");
  WriteText(dir + "/a.csv", "x\n");
  OutputPathOptions options;
  options.inputs = {dir + "/a.csv"};
  EXPECT_EQ(CheckOutputPath(dir + "/a.csv", options).code(),
            StatusCode::kInvalidInput);
  options.inputs.clear();
  options.extensions = {"csv"};
  EXPECT_TRUE(CheckOutputPath(dir + "/b.CSV", options).ok());
  Status s = CheckOutputPath(dir + "/b.mtg", options);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find(".csv"), std::string::npos);
}

TEST(InputPathTest, SpecialFilesAreRefusedWithoutBlocking) {
  const std::string dir = TempDir("in_policy");
  const std::string fifo = dir + "/plant.mtg";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO for reading blocks until a writer comes: run it aside so a
  // regression fails instead of hanging the suite.
  auto result = std::async(std::launch::async, [&] {
    std::string text;
    return ReadFileToString(fifo, &text);
  });
  if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
    // Unblock the reader so the test can finish, then fail.
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    FAIL() << "ReadFileToString blocked on a FIFO";
  }
  Status s = result.get();
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("FIFO"), std::string::npos) << s.message();
  std::string text;
  EXPECT_EQ(ReadFileToString(dir, &text).code(), StatusCode::kInvalidInput);
  EXPECT_EQ(ReadFileToString("/dev/zero", &text).code(),
            StatusCode::kInvalidInput);
  EXPECT_EQ(ReadFileToString(dir + "/missing", &text).code(),
            StatusCode::kNotFound);
  EXPECT_EQ(CheckInputPath(dir).code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace plantkit
