#include "shaderlamps/calibration/correspondence.h"

#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "fiducials";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  WriteFileAtomically(path, text);
  return path;
}

std::string Rows(int n) {
  std::string text;
  for (int i = 0; i < n; ++i) text += std::to_string(i) + ",0.1," + std::to_string(i) + ",0.3,10,20\n";
  return text;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadFiducialsCsv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReadFiducialsCsv, ReadsAndRoundTrips) {
  const std::string path = Write("ok.csv", "id,x,y,z,u,v\n" + Rows(6));
  const auto fiducials = ReadFiducialsCsv(path);
  ASSERT_EQ(fiducials.size(), 6u);
  EXPECT_EQ(fiducials[2].line, 4);
  EXPECT_DOUBLE_EQ(fiducials[2].point_in_world.y(), 2.0);
  WriteFiducialsCsv(path, fiducials);
  const auto again = ReadFiducialsCsv(path);
  EXPECT_EQ(again[5].point_in_world, fiducials[5].point_in_world);
}

TEST(ReadFiducialsCsv, ErrorsNameFileAndLine) {
  std::string p = Write("dup.csv", "id,x,y,z,u,v\n" + Rows(6) + "3,0,0,0,1,1\n");
  EXPECT_EQ(ErrorOf(p), p + ":8: id '3' already used on line 5");
  p = Write("few.csv", "id,x,y,z,u,v\n" + Rows(5));
  EXPECT_EQ(ErrorOf(p), p + ": has 5 fiducials, expected at least 6");
  p = Write("col.csv", "id,x,y,z,u\n" + std::string("1,0,0,0,1\n"));
  EXPECT_EQ(ErrorOf(p), p + ":1: header has no column 'v', expected id,x,y,z,u,v[,weight]");
  p = Write("w.csv", "id,x,y,z,u,v,weight\n1,0,0,0,1,1,-1\n");
  EXPECT_EQ(ErrorOf(p), p + ":2: weight -1 is negative, expected >= 0");
  const std::string broken = std::string(SL_SOURCE_DIR) + "/tests/data/broken/";
  for (const char* name : {"empty.csv", "truncated.csv", "nan.csv", "binary.csv"}) {
    const std::string message = ErrorOf(broken + name);
    EXPECT_EQ(message.rfind(broken + name, 0), 0u) << message;
  }
}

}  // namespace
}  // namespace shaderlamps
