#include "radcam/core/file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "radcam/core/error.h"

namespace radcam {
namespace {

class FileTest : public test::TempDirTest {
 protected:
  std::string ErrorOf(const std::string& path) {
    try {
      ReadWholeFile(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(FileTest, ReadsEveryByteAndNamesThePathAndTheReasonOnFailure) {
  const std::string bytes("a\0b\r\nc", 6);
  const std::string path = (dir_ / "f.bin").string();
  WriteFileAtomically(path, bytes);
  EXPECT_EQ(ReadWholeFile(path), bytes);
  EXPECT_EQ(ErrorOf((dir_ / "missing").string()),
            (dir_ / "missing").string() + ": cannot open: No such file or directory");
  // A folder opens as a stream but cannot be read.
  EXPECT_EQ(ErrorOf(dir_.string()), dir_.string() + ": cannot read: Is a directory");
}

}  // namespace
}  // namespace radcam

namespace radcam {
namespace {

// What a room ships (scenarios, suites, plans) is found by name, a file by its path; anything
// else is named with the shipped names.
TEST_F(FileTest, ShippedNamesAndFilesAreFoundAndOtherNamesListTheShippedOnes) {
  const std::filesystem::path shipped = dir_ / "shipped";
  std::filesystem::create_directories(shipped);
  for (const char* f : {"b.yaml", "a.yaml", "notes.txt"}) std::ofstream(shipped / f) << "x: 1\n";
  EXPECT_EQ(YamlNamesIn(shipped.string()), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(YamlNamesIn((dir_ / "none").string()).empty());
  EXPECT_EQ(FileOrShipped("b", shipped.string(), "plan", "shipped"), (shipped / "b.yaml").string());
  const std::string own = (dir_ / "mine.yaml").string();
  std::ofstream(own) << "x: 2\n";
  EXPECT_EQ(FileOrShipped(own, shipped.string(), "plan", "shipped"), own);
  for (const char* bad : {"c", "../shipped/a", "notes"}) {
    try {
      FileOrShipped(bad, shipped.string(), "plan", "shipped");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()),
                "plan '" + std::string(bad) + "' is neither a file nor a shipped plan (a, b)");
    }
  }
  EXPECT_TRUE(IsPlainName("ego-nuscenes_2.v1"));
  EXPECT_FALSE(IsPlainName("a/b"));
  EXPECT_FALSE(IsPlainName(""));
  EXPECT_FALSE(IsPlainName("a b"));
}

}  // namespace
}  // namespace radcam
