#ifndef PLANTKIT_DATA_FORMATS_MEASUREMENT_TABLE_H_
#define PLANTKIT_DATA_FORMATS_MEASUREMENT_TABLE_H_

#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// A table of measurements as agronomists keep them: named columns, one row per
/// observation, cells kept as text so group columns ("cultivar", "plant") and
/// numbers live side by side.
struct MeasurementTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< each of columns.size() cells
  std::string source;  ///< file name used in messages, may be empty
  /// Source line of each row (the CSV reader fills it; blank lines make it
  /// differ from row + 2). Empty: rows are taken to follow the header.
  std::vector<int> row_lines;

  /// Line of row `r` in the source, for messages.
  int LineOfRow(size_t r) const {
    return r < row_lines.size() ? row_lines[r] : static_cast<int>(r) + 2;
  }

  int num_rows() const { return static_cast<int>(rows.size()); }
  /// Column index, -1 when absent.
  int ColumnIndex(const std::string& name) const;
  /// Parses a whole column as numbers (C locale). Errors name the source, the
  /// line (header is line 1) and the column; empty cells and NaN are errors.
  /// A bad cell is quoted cut to 40 characters.
  Status NumericColumn(const std::string& name,
                       std::vector<double>* values) const;
  /// A whole column as text (group columns: cultivar, plant, shoot). NotFound
  /// names the source and the columns present.
  Status TextColumn(const std::string& name,
                    std::vector<std::string>* values) const;
  /// Ok when the column exists, else the NotFound status naming the columns.
  Status RequireColumn(const std::string& name) const;
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_MEASUREMENT_TABLE_H_
