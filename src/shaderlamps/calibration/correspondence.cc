#include "shaderlamps/calibration/correspondence.h"

#include <unordered_map>

#include <fmt/format.h>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/csv.h"
#include "shaderlamps/core/error.h"

namespace shaderlamps {

std::vector<Correspondence> ReadFiducialsCsv(const std::string& path) {
  const CsvTable table = ReadCsvFile(path);
  int columns[6];
  const char* names[6] = {"id", "x", "y", "z", "u", "v"};
  for (int i = 0; i < 6; ++i) {
    columns[i] = table.Column(names[i]);
    if (columns[i] < 0) {
      throw LineError(path, table.header_line,
                      fmt::format("header has no column '{}', expected id,x,y,z,u,v[,weight]", names[i]));
    }
  }
  const int weight_column = table.Column("weight");
  std::vector<Correspondence> fiducials;
  std::unordered_map<std::string, int> line_of_id;
  for (const CsvRow& row : table.rows) {
    Correspondence c;
    c.id = row.fields[columns[0]];
    c.line = row.line;
    if (c.id.empty()) throw LineError(path, row.line, "empty id");
    auto [it, inserted] = line_of_id.emplace(c.id, row.line);
    if (!inserted) throw LineError(path, row.line, fmt::format("id '{}' already used on line {}", c.id, it->second));
    c.point_in_world = Vec3d(table.GetDouble(row, columns[1]), table.GetDouble(row, columns[2]),
                             table.GetDouble(row, columns[3]));
    c.pixel = Vec2d(table.GetDouble(row, columns[4]), table.GetDouble(row, columns[5]));
    if (weight_column >= 0) {
      c.weight = table.GetDouble(row, weight_column);
      if (c.weight < 0) throw LineError(path, row.line, fmt::format("weight {} is negative, expected >= 0", c.weight));
    }
    fiducials.push_back(c);
  }
  if (fiducials.size() < 6) {
    throw FileError(path, fmt::format("has {} fiducials, expected at least 6", fiducials.size()));
  }
  return fiducials;
}

void WriteFiducialsCsv(const std::string& path, const std::vector<Correspondence>& fiducials) {
  std::string text = "id,x,y,z,u,v,weight\n";
  for (const Correspondence& c : fiducials) {
    text += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", c.id,
                        c.point_in_world.x(), c.point_in_world.y(), c.point_in_world.z(),
                        c.pixel.x(), c.pixel.y(), c.weight);
  }
  WriteFileAtomically(path, text);
}

}  // namespace shaderlamps
