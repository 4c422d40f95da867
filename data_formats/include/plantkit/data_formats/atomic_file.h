#ifndef PLANTKIT_DATA_FORMATS_ATOMIC_FILE_H_
#define PLANTKIT_DATA_FORMATS_ATOMIC_FILE_H_

#include <functional>
#include <ostream>
#include <string>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Writes `path` all or nothing: `write` fills a stream on a temporary file
/// beside `path`, which is renamed over `path` only if `write` returned Ok and
/// the stream is good. On failure no output file is left behind. The
/// safe-output policy of output_path.h applies first: a device, FIFO, socket,
/// directory or an input of this process at `path` is refused, never replaced;
/// a symlink is written through (its target is replaced, the link stays).
Status WriteFileAtomically(const std::string& path,
                           const std::function<Status(std::ostream&)>& write,
                           bool binary = false);

/// Same for writers that need a path (e.g. a library that opens the file
/// itself): `write` receives the temporary path.
Status WriteFileAtomicallyVia(
    const std::string& path,
    const std::function<Status(const std::string& tmp_path)>& write);

/// Reads a whole file; the error names the file. Only regular files are read
/// (a FIFO, device or directory is refused without blocking, see
/// CheckInputPath); the file is registered as an input (RegisterInputFile).
Status ReadFileToString(const std::string& path, std::string* contents);

/// Lower-case extension without the dot ("glb" for "a/b.GLB"), empty when none.
std::string FileExtension(const std::string& path);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_ATOMIC_FILE_H_
