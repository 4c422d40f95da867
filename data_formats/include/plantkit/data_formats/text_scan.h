#ifndef PLANTKIT_DATA_FORMATS_TEXT_SCAN_H_
#define PLANTKIT_DATA_FORMATS_TEXT_SCAN_H_

// The small text-scanning steps every line-oriented reader needs (digitizer
// text, MTG, CSV, OBJ, ASCII clouds), in one place so they behave the same:
// a UTF-8 byte-order mark and CRLF line ends are accepted everywhere, blanks
// are the same characters, numbers are parsed locale-free with from_chars
// (a leading '+' accepted, as spreadsheets write it), and text quoted into an
// error message is shortened and made printable.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace plantkit {
namespace text {

/// Space, tab, CR, vertical tab, form feed (not '\n': lines are split first).
constexpr bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// `s` without leading and trailing blanks.
std::string_view Trim(std::string_view s);

/// ASCII lower case (bytes >= 0x80 unchanged, locale-free).
std::string Lower(std::string_view s);

/// Blank-separated tokens of `s` (views into it).
std::vector<std::string_view> Tokens(std::string_view s);

/// `s` in single quotes for a message: at most `max_chars` characters then
/// "...", control and non-ASCII bytes as \xNN (fuzzed input can be huge or
/// binary).
std::string Quote(std::string_view s, std::size_t max_chars = 40);

/// Why a number did not parse.
enum class NumberError { kOk, kNotANumber, kOutOfRange, kNonFinite };

/// The whole of `s` as a finite double ("+1.5", "1e-3"; not "nan", "inf",
/// "1.5x", "").
NumberError ParseDouble(std::string_view s, double* value);
/// Same, as a bool.
bool ParseFiniteDouble(std::string_view s, double* value);
/// The whole of `s` as a decimal integer (leading '+' or '-').
bool ParseInt64(std::string_view s, std::int64_t* value);
bool ParseInt(std::string_view s, int* value);

/// Splits a buffer into lines: skips a UTF-8 byte-order mark at the start,
/// drops the '\n' and a trailing '\r' of each line, counts lines from 1. The
/// buffer must outlive the scanner. Linear in the buffer size.
class LineScanner {
 public:
  explicit LineScanner(std::string_view text);
  /// The next line (possibly empty); false at the end of the buffer.
  bool Next(std::string_view* line);
  /// 1-based number of the line last returned (0 before the first).
  int line_number() const { return line_number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_number_ = 0;
};

}  // namespace text
}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_TEXT_SCAN_H_
