#ifndef PLANTKIT_DATA_FORMATS_OUTPUT_STAGING_H_
#define PLANTKIT_DATA_FORMATS_OUTPUT_STAGING_H_

#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/output_path.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// All or nothing for a command that writes several files (demo, fit with
/// --report / --species, ...): each output is first written into a hidden
/// staging directory beside its final place (same filesystem, so the final
/// step is a rename), and moved there only by Commit(). Destroying an
/// uncommitted staging removes what was staged, so a failure half way leaves
/// the final paths untouched.
///
///   OutputStaging staging;
///   std::string fit_json;
///   Status s = staging.Stage("out/fit.json", &fit_json, {{"json"}, {}});
///   ... write fit_json (and the others) ...
///   s = staging.Commit();
class OutputStaging {
 public:
  OutputStaging() = default;
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;
  /// Removes the staged files and staging directories unless committed.
  ~OutputStaging();

  /// The path to write instead of `final_path`. The final path is checked
  /// against the output policy (CheckOutputPath with `options`) now, so a bad
  /// output is refused before any work; its directory must exist.
  Status Stage(const std::string& final_path,
               std::string* staged_path,
               const OutputPathOptions& options = {});

  /// Moves every staged file to its final path (the policy is checked again
  /// for all of them before the first move). Files a writer put beside a
  /// staged one (an OBJ's .mtl) move with it into the same final directory.
  Status Commit();

 private:
  struct Directory {
    std::string final_dir;
    std::string staging_dir;
  };
  Status StagingDirFor(const std::string& final_dir, std::string* staging);
  void RemoveStaged();

  std::vector<Directory> dirs_;
  std::vector<std::string> final_paths_;
  bool committed_ = false;
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_OUTPUT_STAGING_H_
