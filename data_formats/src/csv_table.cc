#include "plantkit/data_formats/csv_table.h"

#include <cstdint>
#include <functional>
#include <ostream>
#include <string_view>
#include <vector>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string Trim(const std::string& s, char delimiter) {
  size_t b = 0, e = s.size();
  // A TAB delimiter is never trimmed away (it cannot be inside a cell).
  auto blank = [&](char c) {
    return c == ' ' || (c == '\t' && delimiter != '\t');
  };
  while (b < e && blank(s[b])) ++b;
  while (e > b && blank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// Picks the delimiter from the first line: the most frequent of , ; TAB
// outside quotes; ',' when none occurs (a one-column table). *cells gets the
// number of cells of that line, so the header's cell list is allocated once.
char DetectDelimiter(const std::string& text, size_t begin, size_t* cells) {
  int commas = 0, semicolons = 0, tabs = 0;
  bool quoted = false;
  for (size_t i = begin; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    if (c == '\n' || c == '\r') break;
    if (c == ',') ++commas;
    if (c == ';') ++semicolons;
    if (c == '\t') ++tabs;
  }
  char delimiter = ',';
  if (semicolons > commas && semicolons >= tabs) delimiter = ';';
  if (tabs > commas && tabs > semicolons) delimiter = '\t';
  *cells = 1 + static_cast<size_t>(delimiter == ','   ? commas
                                   : delimiter == ';' ? semicolons
                                                      : tabs);
  return delimiter;
}

// Finds the first name that repeats an earlier one (0-based *first < *second,
// *second the smallest such column, *first its name's first column); at
// most kMaxColumns names. Open-addressing tables of hashes and columns, not
// a node-based map. One table over 10^6 names would be probed at random, a
// cache miss per name, so the time per name would grow with the header:
// the (hash, column) pairs are first partitioned by the hash's top bits
// into buckets of about 4096 names (a counting sort: sequential reads and
// writes), and each bucket gets its own table, which stays in cache. Equal
// names share a hash, so a repeat is found inside one bucket; the stable
// partition keeps each bucket's columns in order, so its first repeat has
// its smallest *second.
constexpr size_t kMaxColumns = 0xffffffffu;

bool FindRepeatedName(const std::vector<std::string>& names,
                      size_t* first,
                      size_t* second) {
  struct Entry {
    uint32_t hash;  // 32 bits of the name's hash
    uint32_t column;
  };
  constexpr uint32_t kEmpty = 0xffffffffu;  // no column has this index
  constexpr size_t kBucketNames = 4096;
  const size_t n = names.size();
  int bucket_bits = 0;  // the top bits of the hash; the slot uses the low
  while ((size_t{1} << bucket_bits) * kBucketNames < n && bucket_bits < 16)
    ++bucket_bits;
  const size_t buckets = size_t{1} << bucket_bits;
  auto bucket_of = [&](uint32_t hash) {
    return bucket_bits == 0 ? size_t{0}
                            : static_cast<size_t>(hash >> (32 - bucket_bits));
  };
  const std::hash<std::string_view> hasher;
  std::vector<uint32_t> hashes(n);
  std::vector<size_t> start(buckets + 1, 0);
  for (size_t c = 0; c < n; ++c) {
    const size_t h = hasher(names[c]);
    hashes[c] = static_cast<uint32_t>(h ^ (h >> 32));
    ++start[bucket_of(hashes[c]) + 1];
  }
  for (size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  std::vector<Entry> entries(n);
  {
    std::vector<size_t> next(start.begin(), start.end() - 1);
    for (size_t c = 0; c < n; ++c) {
      entries[next[bucket_of(hashes[c])]++] =
          Entry{hashes[c], static_cast<uint32_t>(c)};
    }
  }
  bool found = false;
  std::vector<Entry> slots;
  for (size_t b = 0; b < buckets; ++b) {
    const size_t count = start[b + 1] - start[b];
    size_t capacity = 16;
    while (capacity < 2 * count) capacity <<= 1;
    slots.assign(capacity, Entry{0, kEmpty});
    for (size_t e = start[b]; e < start[b + 1]; ++e) {
      const Entry entry = entries[e];
      if (found && entry.column >= *second) break;  // not the first repeat
      size_t i = entry.hash & (capacity - 1);
      while (slots[i].column != kEmpty &&
             !(slots[i].hash == entry.hash &&
               names[slots[i].column] == names[entry.column])) {
        i = (i + 1) & (capacity - 1);
      }
      if (slots[i].column != kEmpty) {
        *first = slots[i].column;
        *second = entry.column;
        found = true;
        break;
      }
      slots[i] = entry;
    }
  }
  return found;
}

}  // namespace

Status ParseCsvTable(const std::string& text,
                     const std::string& source_name,
                     MeasurementTable* table) {
  const std::string where = source_name.empty() ? "csv" : source_name;
  MeasurementTable out;
  out.source = source_name;
  size_t pos = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;
  size_t header_cells = 0;
  const char delimiter = DetectDelimiter(text, pos, &header_cells);

  int line = 1;  // line of the current character (1-based)
  std::vector<std::string> cells;
  cells.reserve(header_cells);
  std::string cell;
  bool cell_quoted = false;  // the current cell started with a quote
  bool cell_blank = true;    // the current cell holds only blanks so far
  bool row_has_content = false;
  int row_line = 1;

  auto end_cell = [&]() {
    cells.push_back(cell_quoted ? cell : Trim(cell, delimiter));
    cell.clear();
    cell_quoted = false;
    cell_blank = true;
  };
  auto end_row = [&]() -> Status {
    end_cell();
    const bool blank =
        !row_has_content && cells.size() == 1 && cells[0].empty();
    if (!blank) {
      if (out.columns.empty()) {
        out.columns = std::move(cells);
        for (size_t c = 0; c < out.columns.size(); ++c) {
          if (out.columns[c].empty()) {
            return Status::InvalidInput(
                FileLineMessage(where, row_line,
                                "empty column name in header (column " +
                                    std::to_string(c + 1) + ")"));
          }
        }
        if (out.columns.size() > kMaxColumns) {
          return Status::InvalidInput(
              FileLineMessage(where, row_line,
                              std::to_string(out.columns.size()) +
                                  " columns in header (at most " +
                                  std::to_string(kMaxColumns) + ")"));
        }
        size_t first = 0, second = 0;
        if (FindRepeatedName(out.columns, &first, &second)) {
          const std::string& name = out.columns[second];
          return Status::InvalidInput(FileLineMessage(
              where, row_line,
              "duplicate column name '" +
                  (name.size() > 40 ? name.substr(0, 40) + "..." : name) +
                  "' (columns " + std::to_string(first + 1) + " and " +
                  std::to_string(second + 1) + ")"));
        }
      } else if (cells.size() != out.columns.size()) {
        return Status::InvalidInput(FileLineMessage(
            where, row_line,
            std::to_string(cells.size()) + " cells, header has " +
                std::to_string(out.columns.size())));
      } else {
        out.rows.push_back(cells);
        out.row_lines.push_back(row_line);
      }
    }
    cells.clear();
    row_has_content = false;
    return Status::Ok();
  };

  while (pos < text.size()) {
    const char c = text[pos];
    if (c == '"' && cell_blank && !cell_quoted) {
      // Quoted cell: read to the closing quote, "" is a literal quote.
      cell.clear();
      cell_quoted = true;
      row_has_content = true;
      const int open_line = line;
      ++pos;
      bool closed = false;
      while (pos < text.size()) {
        const char q = text[pos];
        if (q == '"') {
          if (pos + 1 < text.size() && text[pos + 1] == '"') {
            cell.push_back('"');
            pos += 2;
            continue;
          }
          closed = true;
          ++pos;
          break;
        }
        if (q == '\n') ++line;
        cell.push_back(q);
        ++pos;
      }
      if (!closed) {
        return Status::InvalidInput(
            FileLineMessage(where, open_line, "unterminated quoted field"));
      }
      // Only blanks may follow the closing quote before the delimiter.
      while (pos < text.size() && IsBlank(text[pos]) && text[pos] != delimiter)
        ++pos;
      if (pos < text.size() && text[pos] != delimiter && text[pos] != '\n' &&
          text[pos] != '\r') {
        return Status::InvalidInput(FileLineMessage(
            where, line, "unexpected character after a quoted field"));
      }
      continue;
    }
    if (c == delimiter) {
      row_has_content = true;
      end_cell();
      ++pos;
      continue;
    }
    if (c == '\r' || c == '\n') {
      Status s = end_row();
      if (!s.ok()) return s;
      if (c == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') ++pos;
      ++pos;
      ++line;
      row_line = line;
      continue;
    }
    if (c == '\0') {
      return Status::InvalidInput(
          FileLineMessage(where, line, "NUL byte: not a text file"));
    }
    if (cell_quoted) {
      return Status::InvalidInput(FileLineMessage(
          where, line, "unexpected character after a quoted field"));
    }
    if (!IsBlank(c)) row_has_content = true;
    if (!(c == ' ' || (c == '\t' && delimiter != '\t'))) cell_blank = false;
    cell.push_back(c);
    ++pos;
  }
  if (row_has_content || !cell.empty() || !cells.empty()) {
    Status s = end_row();
    if (!s.ok()) return s;
  }
  if (out.columns.empty()) {
    return Status::InvalidInput(where + ": empty file (no header row)");
  }
  *table = std::move(out);
  return Status::Ok();
}

Status ReadCsvTable(const std::string& path, MeasurementTable* table) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  return ParseCsvTable(text, path, table);
}

std::string CsvTableToString(const MeasurementTable& table) {
  auto quote = [](const std::string& s) {
    bool need = s.empty() ? false
                          : (s.front() == ' ' || s.front() == '\t' ||
                             s.back() == ' ' || s.back() == '\t');
    for (char c : s) {
      if (c == ',' || c == '"' || c == ';' || c == '\n' || c == '\r' ||
          c == '\t' || c == '\0')
        need = true;
    }
    // A leading BOM would be stripped on reading.
    if (s.compare(0, 3, "\xEF\xBB\xBF") == 0) need = true;
    if (!need) return s;
    std::string q = "\"";
    for (char c : s) {
      if (c == '"') q.push_back('"');
      q.push_back(c);
    }
    q.push_back('"');
    return q;
  };
  std::string out;
  auto row = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i) out.push_back(',');
      out += quote(cells[i]);
    }
    // A one-column row with an empty cell would read back as a blank line.
    if (cells.size() == 1 && cells[0].empty()) out += "\"\"";
    out.push_back('\n');
  };
  row(table.columns);
  for (const auto& r : table.rows) row(r);
  return out;
}

Status WriteCsvTable(const std::string& path, const MeasurementTable& table) {
  for (size_t r = 0; r < table.rows.size(); ++r) {
    if (table.rows[r].size() != table.columns.size()) {
      return Status::Internal(path + ": row " + std::to_string(r + 1) +
                              " has " + std::to_string(table.rows[r].size()) +
                              " cells, header has " +
                              std::to_string(table.columns.size()));
    }
  }
  const std::string text = CsvTableToString(table);
  return WriteFileAtomically(path, [&](std::ostream& out) {
    out << text;
    return Status::Ok();
  });
}

}  // namespace plantkit
