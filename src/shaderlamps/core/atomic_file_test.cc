#include "shaderlamps/core/atomic_file.h"

#include <sys/stat.h>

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

// What a reader is given must be a regular file: a pipe would block the read until a writer
// came, a directory or a device is not what the user meant.
TEST(CheckRegularFile, NamesWhatThePathIsInstead) {
  const std::filesystem::path dir = TestDir();
  const std::string regular = (dir / "regular.json").string(), fifo = (dir / "pipe.json").string(),
                    dangling = (dir / "dangling.json").string(), link = (dir / "link.json").string();
  WriteFileAtomically(regular, "{}");
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::remove(dangling);
  std::filesystem::create_symlink(dir / "missing.json", dangling);
  std::filesystem::remove(link);
  std::filesystem::create_symlink(regular, link);
  const auto error = [](const std::string& path) -> std::string {
    try {
      CheckRegularFile(path, "a project file");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error(regular), "no error");
  EXPECT_EQ(error(link), "no error");
  EXPECT_EQ(error(fifo), fifo + ": is not a regular file (a pipe, device or socket), expected a project file");
  EXPECT_EQ(error("/dev/null"), "/dev/null: is not a regular file (a pipe, device or socket), expected a project file");
  EXPECT_EQ(error(dir.string()), dir.string() + ": is a directory, expected a project file");
  EXPECT_EQ(error(dangling), dangling + ": cannot open: no such file");
  EXPECT_EQ(error((dir / "missing.json").string()), (dir / "missing.json").string() + ": cannot open: no such file");
  EXPECT_THROW(ReadFileToString(fifo), InputError);  // at once, not waiting for a writer
  EXPECT_EQ(ReadFileToString(link), "{}");
}

}  // namespace
}  // namespace shaderlamps
