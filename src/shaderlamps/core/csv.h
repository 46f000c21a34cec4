// A strict reader for the small comma-separated files users edit by hand (fiducial clicks).
// The first non-comment line is the header; '#' starts a comment line; blank lines are
// skipped. Every error names the file and the 1-based line.
#pragma once

#include <string>
#include <vector>

namespace shaderlamps {

struct CsvRow {
  int line = 0;                     // 1-based line number in the file
  std::vector<std::string> fields;  // trimmed
};

struct CsvTable {
  std::string file;
  int header_line = 0;
  std::vector<std::string> header;
  std::vector<CsvRow> rows;

  // Index of a header column, or -1.
  int Column(const std::string& name) const;
  // Parses field `column` of `row` as a finite double; InputError naming file:line otherwise.
  double GetDouble(const CsvRow& row, int column) const;
};

// Parses CSV text. Each row must have as many fields as the header.
CsvTable ParseCsv(const std::string& text, const std::string& file);
CsvTable ReadCsvFile(const std::string& path);

}  // namespace shaderlamps
