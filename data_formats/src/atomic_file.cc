#include "plantkit/data_formats/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "plantkit/data_formats/output_path.h"

namespace plantkit {
namespace {

// Unique per process and call, so two writers in one process never share a
// temporary file.
std::string TempPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." +
         std::to_string(counter++);
}

}  // namespace

Status WriteFileAtomicallyVia(
    const std::string& path,
    const std::function<Status(const std::string& tmp_path)>& write) {
  // The safe-output policy (output_path.h): never replace a device, FIFO,
  // directory or an input; write through a symlink to its target.
  std::string target;
  Status status = ResolveOutputPath(path, &target);
  if (!status.ok()) return status;
  const std::string tmp = TempPathFor(target);
  status = write(tmp);
  if (!status.ok()) {
    std::remove(tmp.c_str());
    return status;
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Status::IoError(path + ": cannot write: " + why);
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path,
                           const std::function<Status(std::ostream&)>& write,
                           bool binary) {
  return WriteFileAtomicallyVia(path, [&](const std::string& tmp) {
    std::ofstream out(
        tmp, binary ? std::ios::binary | std::ios::out : std::ios::out);
    if (!out) {
      return Status::IoError(
          path + ": cannot open for writing: " + std::strerror(errno));
    }
    Status status = write(out);
    if (!status.ok()) return status;
    out.flush();
    if (!out) return Status::IoError(path + ": write failed");
    return Status::Ok();
  });
}

Status ReadFileToString(const std::string& path, std::string* contents) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the fstat below
  // then refuses anything that is not a regular file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) {
      return Status::NotFound(path + ": cannot open: " + std::strerror(err));
    }
    if (err == ENXIO || err == EISDIR) return CheckInputPath(path);
    return Status::IoError(path + ": cannot open: " + std::strerror(err));
  }
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    Status s = CheckInputPath(path);
    return s.ok() ? Status::InvalidInput(path + ": not a regular file") : s;
  }
  RegisterInputFile(path);
  std::string text;
  text.reserve(static_cast<size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      return Status::IoError(path + ": read failed: " + why);
    }
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  *contents = std::move(text);
  return Status::Ok();
}

std::string FileExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace plantkit
