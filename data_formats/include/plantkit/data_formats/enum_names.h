#ifndef PLANTKIT_DATA_FORMATS_ENUM_NAMES_H_
#define PLANTKIT_DATA_FORMATS_ENUM_NAMES_H_

// One enum <-> name table per enum instead of a hand-written ToString switch
// and FromString if-chain kept in step by hand:
//
//   constexpr EnumName<TipPosture> kTipNames[] = {
//       {TipPosture::kOblique, "oblique"}, {TipPosture::kCuspidal,
//       "cuspidal"}};
//   const char* ToString(TipPosture t) { return NameOf(kTipNames, t); }
//   bool FromString(const std::string& s, TipPosture* t) {
//     return ValueOf(kTipNames, s, t);
//   }
//
// A value may have several rows (aliases accepted when reading, e.g. "inches"
// beside "in"); NameOf returns the first.

#include <cstddef>
#include <string>
#include <string_view>

namespace plantkit {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

/// Name of `value` (its first row), `fallback` when the table lacks it.
template <typename Enum, std::size_t N>
constexpr const char* NameOf(const EnumName<Enum> (&table)[N],
                             Enum value,
                             const char* fallback = "unknown") {
  for (const EnumName<Enum>& e : table) {
    if (e.value == value) return e.name;
  }
  return fallback;
}

/// Sets *value from an exact (case-sensitive) name; false, *value untouched,
/// when no row has that name.
template <typename Enum, std::size_t N>
bool ValueOf(const EnumName<Enum> (&table)[N],
             std::string_view name,
             Enum* value) {
  for (const EnumName<Enum>& e : table) {
    if (name == e.name) {
      *value = e.value;
      return true;
    }
  }
  return false;
}

/// "a, b or c" over the first name of each value, for messages that list
/// what is accepted.
template <typename Enum, std::size_t N>
std::string NameList(const EnumName<Enum> (&table)[N]) {
  std::string out;
  std::size_t listed = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (NameOf(table, table[i].value) == table[i].name) ++count;
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (NameOf(table, table[i].value) != table[i].name) continue;  // alias
    if (listed > 0) out += listed + 1 == count ? " or " : ", ";
    out += table[i].name;
    ++listed;
  }
  return out;
}

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_ENUM_NAMES_H_
