#include "plantkit/data_formats/atomic_file.h"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace plantkit {
namespace {

std::string TempPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

}  // namespace

Status WriteFileAtomicallyVia(
    const std::string& path,
    const std::function<Status(const std::string& tmp_path)>& write) {
  const std::string tmp = TempPathFor(path);
  Status status = write(tmp);
  if (!status.ok()) {
    std::remove(tmp.c_str());
    return status;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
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
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status::NotFound(path + ": cannot open: " + std::strerror(errno));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::IoError(path + ": read failed");
  *contents = buffer.str();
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
