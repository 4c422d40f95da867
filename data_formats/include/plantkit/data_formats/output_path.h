#ifndef PLANTKIT_DATA_FORMATS_OUTPUT_PATH_H_
#define PLANTKIT_DATA_FORMATS_OUTPUT_PATH_H_

#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// The safe-output policy. Every writer goes through WriteFileAtomically
/// (atomic_file.h), which applies it; commands call CheckOutputPath early so a
/// bad -o is refused before any work. An output path is refused (bad input,
/// exit 2) when:
///  - it is empty, is "/" or ends in '/' (it names a directory, not a file);
///  - its directory does not exist or is not a directory;
///  - something that is not a regular file is at the path (directory,
///    character or block device, FIFO, socket): it is never replaced;
///  - it is the same file (device and inode) as an input: one named in
///    `inputs`, or, once SetGuardInputFiles(true) was called (the plantkit
///    command line does it first thing), any file this process read through
///    ReadFileToString / RegisterInputFile (so `measure tree.mtg -o tree.mtg`
///    cannot destroy the plant);
///  - `extensions` is not empty and the path's extension is not one of them.
/// Symlinks are written through: the file the link points to is replaced
/// atomically (temporary file beside the target, then rename) and the link
/// stays a link. A dangling link or a loop of links is refused.
struct OutputPathOptions {
  /// Lower-case extensions without the dot ("csv"); empty = any.
  std::vector<std::string> extensions;
  /// Input files the output must not be (in addition to the registered ones).
  std::vector<std::string> inputs;
};

/// Ok when `path` may be written under the policy above; otherwise a message
/// naming the path and the reason.
Status CheckOutputPath(const std::string& path,
                       const OutputPathOptions& options = {});

/// The file a write to `path` replaces: `path` itself, or the final target
/// when `path` is a symlink. Applies CheckOutputPath (without extensions).
Status ResolveOutputPath(const std::string& path, std::string* target);

/// The input policy: `path` must name an existing regular file (a symlink to
/// one is fine). Directories, FIFOs, devices and sockets are refused up front
/// without being opened (opening a FIFO blocks until a writer comes).
/// Not found -> kNotFound; not a regular file -> kInvalidInput.
Status CheckInputPath(const std::string& path);

/// Turns the process-wide guard on or off (default off, so a library user
/// may write, read and rewrite one file): when on, no write replaces a file
/// this process read. The plantkit command line turns it on in main().
void SetGuardInputFiles(bool on);
bool GuardInputFiles();

/// Records `path` (its device and inode) as an input of this process, so no
/// output replaces it while the guard is on. ReadFileToString calls it for
/// every file it reads; readers that open files another way call it
/// themselves.
void RegisterInputFile(const std::string& path);

/// Forgets one registered input: a command that updates a file in place on
/// purpose (fit --species S.json reads S.json and writes it back) says so.
void ForgetInputFile(const std::string& path);

/// Forgets every registered input (for long-lived processes and tests that
/// read a file and then rewrite it on purpose).
void ForgetInputFiles();

/// "FIFO", "directory", "character device", ... for the file at `path` (no
/// symlink following), or "" when nothing is there.
std::string FileKind(const std::string& path);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_OUTPUT_PATH_H_
