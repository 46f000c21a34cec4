#include "shaderlamps/core/atomic_file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

// One directory per test: ctest runs them in parallel processes.
std::filesystem::path TestDir() {
  auto dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "atomic_file" /
             ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(WriteFileAtomically, WritesAndReplaces) {
  const std::string path = (TestDir() / "a.txt").string();
  WriteFileAtomically(path, "first");
  EXPECT_EQ(ReadFileToString(path), "first");
  WriteFileAtomically(path, "second");
  EXPECT_EQ(ReadFileToString(path), "second");
  for (const auto& entry : std::filesystem::directory_iterator(TestDir())) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

TEST(WriteFileAtomically, FailedWriterLeavesOldFileIntact) {
  const std::string path = (TestDir() / "b.txt").string();
  WriteFileAtomically(path, "precious calibration");
  EXPECT_THROW(WriteFileAtomicallyWith(path,
                                       [](const std::string& temp) {
                                         WriteFileAtomically(temp, "half");
                                         throw std::runtime_error("disk full");
                                       }),
               std::runtime_error);
  EXPECT_EQ(ReadFileToString(path), "precious calibration");
  for (const auto& entry : std::filesystem::directory_iterator(TestDir())) {
    EXPECT_EQ(entry.path().string().find("b.txt.tmp"), std::string::npos) << entry.path();
  }
}

TEST(WriteFileAtomically, MissingDirectoryIsAnInputError) {
  EXPECT_THROW(WriteFileAtomically("/nonexistent-dir-xyz/file.txt", "x"), InputError);
}

TEST(ReadFileToString, MissingFileNamesThePath) {
  try {
    ReadFileToString("/nonexistent-file.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-file.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace shaderlamps
