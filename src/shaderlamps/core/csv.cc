#include "shaderlamps/core/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

std::string Trim(const std::string& s) {
  size_t begin = 0, end = s.size();
  while (begin < end && (s[begin] == ' ' || s[begin] == '\t' || s[begin] == '\r')) ++begin;
  while (end > begin && (s[end - 1] == ' ' || s[end - 1] == '\t' || s[end - 1] == '\r')) --end;
  return s.substr(begin, end - begin);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos
                                                                        : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

double CsvTable::GetDouble(const CsvRow& row, int column) const {
  const std::string& text = row.fields.at(column);
  const std::string& name = header.at(column);
  if (text.empty()) throw LineError(file, row.line, fmt::format("column '{}' is empty, expected a number", name));
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    throw LineError(file, row.line,
                    fmt::format("column '{}' is '{}', expected a finite number", name, text));
  }
  return value;
}

CsvTable ParseCsv(const std::string& text, const std::string& file) {
  if (text.find('\0') != std::string::npos) {
    throw FileError(file, "contains NUL bytes, expected a text CSV file");
  }
  CsvTable table;
  table.file = file;
  // A UTF-8 byte order mark (spreadsheets' "CSV UTF-8") is not part of the first column's name.
  size_t start = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  int line_number = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = Trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields = SplitFields(line);
    if (table.header.empty()) {
      // Spreadsheets set to a comma as the decimal mark write ';' between columns.
      for (const char separator : {';', '\t'}) {
        if (fields.size() == 1 && line.find(separator) != std::string::npos) {
          throw LineError(file, line_number,
                          fmt::format("header '{}' has its columns separated by '{}', expected commas", line,
                                      separator == '\t' ? "\\t" : ";"));
        }
      }
      table.header = std::move(fields);
      table.header_line = line_number;
      continue;
    }
    if (fields.size() != table.header.size()) {
      throw LineError(file, line_number,
                      fmt::format("has {} fields, expected {} as in the header", fields.size(),
                                  table.header.size()));
    }
    table.rows.push_back({line_number, std::move(fields)});
  }
  if (table.header.empty()) throw FileError(file, "is empty, expected a header line");
  return table;
}

CsvTable ReadCsvFile(const std::string& path) { return ParseCsv(ReadFileToString(path), path); }

}  // namespace shaderlamps
