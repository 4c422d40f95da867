#include "plantkit/data_formats/measurement_table.h"

#include <cmath>
#include <cstdlib>
#include <locale>
#include <sstream>

namespace plantkit {

int MeasurementTable::ColumnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Status MeasurementTable::NumericColumn(const std::string& name,
                                       std::vector<double>* values) const {
  const std::string where = source.empty() ? std::string("table") : source;
  const int c = ColumnIndex(name);
  if (c < 0) {
    std::string have;
    for (const std::string& col : columns)
      have += (have.empty() ? "" : ", ") + col;
    return Status::NotFound(where + ": no column '" + name +
                            "' (columns: " + have + ")");
  }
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
      return Status::InvalidInput(where + ":" + std::to_string(r + 2) +
                                  ": column '" + name + "': '" + cell +
                                  "' is not a finite number");
    }
    values->push_back(v);
  }
  return Status::Ok();
}

}  // namespace plantkit
