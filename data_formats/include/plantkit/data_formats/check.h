#ifndef PLANTKIT_DATA_FORMATS_CHECK_H_
#define PLANTKIT_DATA_FORMATS_CHECK_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace plantkit {
namespace internal {

// Collects a message and throws std::invalid_argument when destroyed; used by
// PLANTKIT_CHECK for broken preconditions (tier c of the error model). Never
// aborts.
class CheckFailure {
 public:
  CheckFailure(const char* function, const char* condition) {
    stream_ << "ERROR (" << function << "): check failed: " << condition
            << ": ";
  }
  [[noreturn]] ~CheckFailure() noexcept(false) {
    throw std::invalid_argument(stream_.str());
  }
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

}  // namespace internal
}  // namespace plantkit

/// PLANTKIT_CHECK(n > 0) << "n = " << n; throws std::invalid_argument naming
/// the function.
#define PLANTKIT_CHECK(condition) \
  if (condition) {                \
  } else                          \
    ::plantkit::internal::CheckFailure(__func__, #condition).stream()

#endif  // PLANTKIT_DATA_FORMATS_CHECK_H_
