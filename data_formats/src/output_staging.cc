#include "plantkit/data_formats/output_staging.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace plantkit {
namespace {

std::string DirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string BaseOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Regular files directly inside `dir` (the staging directory holds nothing
// else).
std::vector<std::string> FilesIn(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return names;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    names.push_back(name);
  }
  ::closedir(d);
  return names;
}

}  // namespace

OutputStaging::~OutputStaging() {
  if (!committed_) RemoveStaged();
}

void OutputStaging::RemoveStaged() {
  for (const Directory& d : dirs_) {
    for (const std::string& name : FilesIn(d.staging_dir))
      std::remove((d.staging_dir + "/" + name).c_str());
    ::rmdir(d.staging_dir.c_str());
  }
  dirs_.clear();
}

Status OutputStaging::StagingDirFor(const std::string& final_dir,
                                    std::string* staging) {
  for (const Directory& d : dirs_) {
    if (d.final_dir == final_dir) {
      *staging = d.staging_dir;
      return Status::Ok();
    }
  }
  std::string templ = final_dir + "/.plantkit-staging-XXXXXX";
  if (::mkdtemp(&templ[0]) == nullptr) {
    return Status::IoError(final_dir + ": cannot create a staging directory: " +
                           std::strerror(errno));
  }
  dirs_.push_back({final_dir, templ});
  *staging = templ;
  return Status::Ok();
}

Status OutputStaging::Stage(const std::string& final_path,
                            std::string* staged_path,
                            const OutputPathOptions& options) {
  Status s = CheckOutputPath(final_path, options);
  if (!s.ok()) return s;
  for (const std::string& p : final_paths_) {
    if (p == final_path) {
      return Status::InvalidInput(final_path +
                                  ": named twice as an output of one command");
    }
  }
  std::string staging;
  s = StagingDirFor(DirOf(final_path), &staging);
  if (!s.ok()) return s;
  final_paths_.push_back(final_path);
  *staged_path = staging + "/" + BaseOf(final_path);
  return Status::Ok();
}

Status OutputStaging::Commit() {
  if (committed_) return Status::Ok();
  // Check every destination before moving the first file.
  struct Move {
    std::string from, to;
  };
  std::vector<Move> moves;
  for (const Directory& d : dirs_) {
    for (const std::string& name : FilesIn(d.staging_dir)) {
      std::string target;
      Status s = ResolveOutputPath(d.final_dir + "/" + name, &target);
      if (!s.ok()) return s;
      moves.push_back({d.staging_dir + "/" + name, target});
    }
  }
  for (const Move& m : moves) {
    if (std::rename(m.from.c_str(), m.to.c_str()) != 0) {
      return Status::IoError(m.to + ": cannot move the staged output there: " +
                             std::strerror(errno));
    }
  }
  committed_ = true;
  for (const Directory& d : dirs_) ::rmdir(d.staging_dir.c_str());
  dirs_.clear();
  return Status::Ok();
}

}  // namespace plantkit
