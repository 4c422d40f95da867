#include "plantkit/data_formats/measurement_table.h"

#include <cmath>
#include <cstdlib>
#include <locale>
#include <sstream>

namespace plantkit {
namespace {

// A cell or name quoted in a message, cut so a 10 MB cell is not echoed whole.
std::string Quoted(const std::string& text, size_t max = 40) {
  if (text.size() <= max) return "'" + text + "'";
  return "'" + text.substr(0, max) + "...' (" + std::to_string(text.size()) +
         " characters)";
}

}  // namespace

int MeasurementTable::ColumnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Status MeasurementTable::RequireColumn(const std::string& name) const {
  if (ColumnIndex(name) >= 0) return Status::Ok();
  // At most 20 names, each cut, so a header of 10^6 columns stays one line.
  constexpr size_t kMaxNames = 20;
  std::string have;
  for (size_t i = 0; i < columns.size() && i < kMaxNames; ++i)
    have += (have.empty() ? "" : ", ") + (columns[i].size() > 30
                                              ? columns[i].substr(0, 30) + "..."
                                              : columns[i]);
  if (columns.size() > kMaxNames)
    have += ", ... (" + std::to_string(columns.size()) + " columns)";
  return Status::NotFound((source.empty() ? std::string("table") : source) +
                          ": no column " + Quoted(name) + " (columns: " + have +
                          ")");
}

Status MeasurementTable::TextColumn(const std::string& name,
                                    std::vector<std::string>* values) const {
  Status s = RequireColumn(name);
  if (!s.ok()) return s;
  const int c = ColumnIndex(name);
  values->clear();
  values->reserve(rows.size());
  for (const auto& row : rows) values->push_back(row.at(c));
  return Status::Ok();
}

Status MeasurementTable::NumericColumn(const std::string& name,
                                       std::vector<double>* values) const {
  const std::string where = source.empty() ? std::string("table") : source;
  Status s = RequireColumn(name);
  if (!s.ok()) return s;
  const int c = ColumnIndex(name);
  values->clear();
  values->reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::string& cell = rows[r].at(c);
    std::istringstream in(cell);
    in.imbue(std::locale::classic());
    double v = 0.0;
    in >> v;
    const bool consumed = in && (in >> std::ws).eof();
    if (cell.empty() || !consumed || !std::isfinite(v)) {
      return Status::InvalidInput(where + ":" + std::to_string(LineOfRow(r)) +
                                  ": column " + Quoted(name) + ": " +
                                  Quoted(cell) + " is not a finite number");
    }
    values->push_back(v);
  }
  return Status::Ok();
}

}  // namespace plantkit
