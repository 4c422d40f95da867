#ifndef PLANTKIT_DATA_FORMATS_SRC_JSON_PATH_READER_H_
#define PLANTKIT_DATA_FORMATS_SRC_JSON_PATH_READER_H_

// Reads the members of one JSON object by name and type, naming the JSON
// path of a bad or unknown member in its error ("s.json: /meshing/tip: must
// be one of oblique, cuspidal"). Internal to data_formats: the species file
// sections use it so a new section is a dozen lines.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace internal {

class JsonPathReader {
 public:
  using json = nlohmann::json;

  // `path` is the JSON pointer of `object` ("" for the document root).
  JsonPathReader(const json& object, std::string source, std::string path)
      : object_(object), source_(std::move(source)), path_(std::move(path)) {}

  const json& object() const { return object_; }
  std::string Path(const std::string& key) const { return path_ + "/" + key; }

  Status Bad(const std::string& key, const std::string& what) const {
    return Status::InvalidInput(
        source_ + ": " +
        (key.empty() ? (path_.empty() ? "/" : path_) : Path(key)) + ": " +
        what);
  }

  // Ok when the value is an object; call first.
  Status RequireObject() const {
    if (object_.is_object()) return Status::Ok();
    return Bad("", "must be an object");
  }

  // Marks `key` as known; returns its value or nullptr when absent.
  const json* Member(const std::string& key) {
    known_.insert(key);
    auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  Status String(const std::string& key, std::optional<std::string>* out) {
    const json* v = Member(key);
    if (!v) return Status::Ok();
    if (!v->is_string()) return Bad(key, "must be a string");
    *out = v->get<std::string>();
    return Status::Ok();
  }
  Status String(const std::string& key, std::string* out) {
    std::optional<std::string> v;
    Status s = String(key, &v);
    if (s.ok() && v) *out = *v;
    return s;
  }

  Status OneOf(const std::string& key,
               std::initializer_list<const char*> allowed,
               std::optional<std::string>* out) {
    std::optional<std::string> v;
    Status s = String(key, &v);
    if (!s.ok() || !v) return s;
    std::string list;
    for (const char* a : allowed) {
      if (*v == a) {
        *out = v;
        return Status::Ok();
      }
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    return Bad(key, "'" + *v + "' (must be one of " + list + ")");
  }

  // A finite number in [lo, hi]; `unit` is named in the message.
  Status Number(const std::string& key,
                double lo,
                double hi,
                const std::string& unit,
                std::optional<double>* out) {
    const json* v = Member(key);
    if (!v) return Status::Ok();
    const std::string range = "[" + Format(lo) + ", " + Format(hi) + "]" +
                              (unit.empty() ? "" : " " + unit);
    if (!v->is_number()) return Bad(key, "must be a number in " + range);
    const double d = v->get<double>();
    if (!std::isfinite(d) || d < lo || d > hi)
      return Bad(key, Format(d) + " (must be in " + range + ")");
    *out = d;
    return Status::Ok();
  }
  Status Number(const std::string& key,
                double lo,
                double hi,
                const std::string& unit,
                double* out) {
    std::optional<double> v;
    Status s = Number(key, lo, hi, unit, &v);
    if (s.ok() && v) *out = *v;
    return s;
  }

  // An integral number in [lo, hi] (6 and 6.0 both read).
  Status Integer(const std::string& key,
                 double lo,
                 double hi,
                 std::optional<int64_t>* out) {
    const json* v = Member(key);
    if (!v) return Status::Ok();
    const std::string range = "[" + Format(lo) + ", " + Format(hi) + "]";
    if (!v->is_number()) return Bad(key, "must be an integer in " + range);
    const double d = v->get<double>();
    if (!std::isfinite(d) || d != std::floor(d))
      return Bad(key, Format(d) + " (must be an integer in " + range + ")");
    if (d < lo || d > hi)
      return Bad(key, Format(d) + " (must be in " + range + ")");
    *out = v->is_number_unsigned()
               ? static_cast<int64_t>(v->get<uint64_t>() > INT64_MAX
                                          ? INT64_MAX
                                          : v->get<uint64_t>())
               : static_cast<int64_t>(d);
    return Status::Ok();
  }
  Status Int(const std::string& key, int lo, int hi, std::optional<int>* out) {
    std::optional<int64_t> v;
    Status s = Integer(key, lo, hi, &v);
    if (s.ok() && v) *out = static_cast<int>(*v);
    return s;
  }

  Status Bool(const std::string& key, std::optional<bool>* out) {
    const json* v = Member(key);
    if (!v) return Status::Ok();
    if (!v->is_boolean()) return Bad(key, "must be true or false");
    *out = v->get<bool>();
    return Status::Ok();
  }

  // The first member not named by a call above, or "" when all are known.
  std::string FirstUnknown() const {
    for (auto it = object_.begin(); it != object_.end(); ++it)
      if (!known_.count(it.key())) return it.key();
    return "";
  }
  // InvalidInput naming the first unknown member and the known ones.
  Status RejectUnknown() const {
    const std::string key = FirstUnknown();
    if (key.empty()) return Status::Ok();
    std::string list;
    for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
    return Bad(key, "unknown key (known here: " + list + ")");
  }

  static std::string Format(double d) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", d);
    return buf;
  }

 private:
  const json& object_;
  std::string source_;
  std::string path_;
  std::set<std::string> known_;
};

}  // namespace internal
}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SRC_JSON_PATH_READER_H_
