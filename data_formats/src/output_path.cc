#include "plantkit/data_formats/output_path.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <set>
#include <utility>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

// Symlink hops followed before a chain is called a loop (Linux's MAXSYMLINKS).
constexpr int kMaxSymlinkHops = 40;

using FileId = std::pair<dev_t, ino_t>;

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::set<FileId>& Registry() {
  static std::set<FileId> s;
  return s;
}

std::string KindOf(mode_t mode) {
  if (S_ISREG(mode)) return "regular file";
  if (S_ISDIR(mode)) return "directory";
  if (S_ISCHR(mode)) return "character device";
  if (S_ISBLK(mode)) return "block device";
  if (S_ISFIFO(mode)) return "FIFO";
  if (S_ISSOCK(mode)) return "socket";
  if (S_ISLNK(mode)) return "symlink";
  return "special file";
}

std::string DirName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::atomic<bool>& GuardFlag() {
  static std::atomic<bool> on{false};
  return on;
}

bool SameAsRegisteredInput(const struct stat& st) {
  if (!GuardFlag()) return false;
  std::lock_guard<std::mutex> lock(RegistryMutex());
  return Registry().count({st.st_dev, st.st_ino}) > 0;
}

}  // namespace

std::string FileKind(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) return "";
  return KindOf(st.st_mode);
}

Status ResolveOutputPath(const std::string& path, std::string* target) {
  if (path.empty()) return Status::InvalidInput("output path is empty");
  if (path.back() == '/') {
    return Status::InvalidInput(path +
                                ": output path names a directory, not a file");
  }
  std::string current = path;
  struct stat st;
  for (int hop = 0;; ++hop) {
    if (::lstat(current.c_str(), &st) != 0) {
      if (errno != ENOENT) {
        return Status::IoError(
            path + ": cannot inspect output path: " + std::strerror(errno));
      }
      if (current != path) {
        return Status::InvalidInput(path + ": symlink to missing '" + current +
                                    "'; refusing to write through it");
      }
      break;  // A new file.
    }
    if (!S_ISLNK(st.st_mode)) {
      if (!S_ISREG(st.st_mode)) {
        return Status::InvalidInput(
            path + ": is a " + KindOf(st.st_mode) +
            (current != path ? " (through a symlink)" : "") +
            "; refusing to replace it (outputs go to regular files only)");
      }
      break;
    }
    if (hop >= kMaxSymlinkHops) {
      return Status::InvalidInput(path + ": too many levels of symlinks");
    }
    std::string link(static_cast<size_t>(st.st_size > 0 ? st.st_size : 255) + 1,
                     '\0');
    const ssize_t n = ::readlink(current.c_str(), &link[0], link.size());
    if (n < 0) {
      return Status::IoError(path +
                             ": cannot read symlink: " + std::strerror(errno));
    }
    link.resize(static_cast<size_t>(n));
    current = (!link.empty() && link[0] == '/') ? link
                                                : DirName(current) + "/" + link;
  }
  const std::string dir = DirName(current);
  struct stat dst;
  if (::stat(dir.c_str(), &dst) != 0) {
    return Status::InvalidInput(path + ": output directory '" + dir +
                                "' does not exist");
  }
  if (!S_ISDIR(dst.st_mode)) {
    return Status::InvalidInput(path + ": '" + dir + "' is not a directory");
  }
  if (::stat(current.c_str(), &st) == 0 && SameAsRegisteredInput(st)) {
    return Status::InvalidInput(
        path + ": is an input of this command; refusing to overwrite it");
  }
  *target = current;
  return Status::Ok();
}

Status CheckOutputPath(const std::string& path,
                       const OutputPathOptions& options) {
  std::string target;
  Status s = ResolveOutputPath(path, &target);
  if (!s.ok()) return s;
  if (!options.extensions.empty()) {
    const std::string ext = FileExtension(path);
    if (std::find(options.extensions.begin(), options.extensions.end(), ext) ==
        options.extensions.end()) {
      std::string list;
      for (const std::string& e : options.extensions)
        list += (list.empty() ? "." : ", .") + e;
      return Status::InvalidInput(path + ": output extension must be " + list);
    }
  }
  struct stat out_st;
  if (::stat(target.c_str(), &out_st) == 0) {
    for (const std::string& input : options.inputs) {
      struct stat in_st;
      if (::stat(input.c_str(), &in_st) == 0 && in_st.st_dev == out_st.st_dev &&
          in_st.st_ino == out_st.st_ino) {
        return Status::InvalidInput(path + ": is the input '" + input +
                                    "'; refusing to overwrite it");
      }
    }
  }
  return Status::Ok();
}

Status CheckInputPath(const std::string& path) {
  if (path.empty()) return Status::InvalidInput("input path is empty");
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    return Status::NotFound(path + ": cannot open: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    return Status::InvalidInput(path + ": is a " + KindOf(st.st_mode) +
                                ", not a regular file");
  }
  return Status::Ok();
}

void SetGuardInputFiles(bool on) { GuardFlag() = on; }
bool GuardInputFiles() { return GuardFlag(); }

void RegisterInputFile(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return;
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().insert({st.st_dev, st.st_ino});
}

void ForgetInputFile(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return;
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().erase({st.st_dev, st.st_ino});
}

void ForgetInputFiles() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().clear();
}

}  // namespace plantkit
