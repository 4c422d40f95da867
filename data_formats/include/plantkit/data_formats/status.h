#ifndef PLANTKIT_DATA_FORMATS_STATUS_H_
#define PLANTKIT_DATA_FORMATS_STATUS_H_

#include <string>
#include <utility>

namespace plantkit {

/// What kind of failure a Status carries. Bad input (a file, a device stream, a
/// parameter) is kInvalidInput; the CLI maps it to exit code 2, everything else
/// to 1.
enum class StatusCode {
  kOk = 0,
  kInvalidInput,  ///< malformed file, corrupt stream, impossible parameter
  kIoError,       ///< could not open, read or write
  kNotFound,      ///< missing file, device or column
  kUnavailable,   ///< device gone, firmware not loaded, timeout
  kInternal,      ///< a bug: an invariant of ours did not hold
};

const char* ToString(StatusCode code);

/// Result of a recoverable operation (I/O, parsing, device). The message names
/// the file, line or field, e.g. "tree.mtg:12: unknown class 'Q' in 'Q1'".
class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message)
      : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }
  static Status InvalidInput(std::string m) {
    return Status(StatusCode::kInvalidInput, std::move(m));
  }
  static Status IoError(std::string m) {
    return Status(StatusCode::kIoError, std::move(m));
  }
  static Status NotFound(std::string m) {
    return Status(StatusCode::kNotFound, std::move(m));
  }
  static Status Unavailable(std::string m) {
    return Status(StatusCode::kUnavailable, std::move(m));
  }
  static Status Internal(std::string m) {
    return Status(StatusCode::kInternal, std::move(m));
  }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  /// "invalid input: tree.mtg:12: ..." or "ok".
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

/// "file:line: message", the prefix every parser uses.
std::string FileLineMessage(const std::string& file,
                            int line,
                            const std::string& message);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_STATUS_H_
