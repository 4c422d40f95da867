// libFuzzer target for the CSV table reader (and the numeric column parser
// fed by it).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/csv_table.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::MeasurementTable table;
  if (!plantkit::ParseCsvTable(text, "fuzz.csv", &table).ok()) return 0;
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size()) __builtin_trap();
  }
  std::vector<double> values;
  for (const auto& c : table.columns) (void)table.NumericColumn(c, &values);
  // What we write we must read back identically.
  plantkit::MeasurementTable back;
  if (!plantkit::ParseCsvTable(plantkit::CsvTableToString(table), "rt.csv",
                               &back)
           .ok())
    __builtin_trap();
  if (back.columns != table.columns || back.rows != table.rows)
    __builtin_trap();
  return 0;
}
