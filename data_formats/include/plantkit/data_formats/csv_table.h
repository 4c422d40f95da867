#ifndef PLANTKIT_DATA_FORMATS_CSV_TABLE_H_
#define PLANTKIT_DATA_FORMATS_CSV_TABLE_H_

#include <string>

#include "plantkit/data_formats/measurement_table.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Parses CSV text as field sheets come out of spreadsheets: a header row,
/// then one row per observation. The delimiter (',', ';' or TAB) is detected
/// from the header line (the most frequent one outside quotes). Fields may be
/// quoted ("a, b" and "say ""hi"""), lines may end in CRLF, a UTF-8 BOM is
/// skipped, blank lines are ignored and unquoted cells are trimmed. Cells stay
/// text; numbers are parsed later with MeasurementTable::NumericColumn (C
/// locale, '.' decimals). Errors name `source_name` and the line:
/// "leaves.csv:12: 5 cells, header has 18".
Status ParseCsvTable(const std::string& text,
                     const std::string& source_name,
                     MeasurementTable* table);

/// Reads and parses a CSV file; table->source is set to `path`.
Status ReadCsvTable(const std::string& path, MeasurementTable* table);

/// Serializes with ',' and '\n', quoting cells that contain ',', '"', ';',
/// CR, LF or leading/trailing blanks, so ParseCsvTable reads it back exactly.
std::string CsvTableToString(const MeasurementTable& table);

/// Writes the table all or nothing (WriteFileAtomically).
Status WriteCsvTable(const std::string& path, const MeasurementTable& table);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_CSV_TABLE_H_
