#ifndef PLANTKIT_MODELING_FLOWER_SRC_NAME_TABLE_H_
#define PLANTKIT_MODELING_FLOWER_SRC_NAME_TABLE_H_

// One enum <-> string table helper for the flower and inflorescence enums.
#include <string>

namespace plantkit {
namespace flower {
namespace internal {

template <typename E>
struct NameEntry {
  E value;
  const char* name;
};

template <typename E, size_t N>
const char* NameOf(const NameEntry<E> (&table)[N], E value) {
  for (const auto& e : table) {
    if (e.value == value) return e.name;
  }
  return "unknown";
}

template <typename E, size_t N>
bool ValueOf(const NameEntry<E> (&table)[N],
             const std::string& name,
             E* value) {
  for (const auto& e : table) {
    if (name == e.name) {
      *value = e.value;
      return true;
    }
  }
  return false;
}

template <typename E, size_t N>
std::string NameList(const NameEntry<E> (&table)[N]) {
  std::string out;
  for (size_t i = 0; i < N; ++i) {
    if (i) out += i + 1 == N ? " or " : ", ";
    out += table[i].name;
  }
  return out;
}

}  // namespace internal
}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_SRC_NAME_TABLE_H_
