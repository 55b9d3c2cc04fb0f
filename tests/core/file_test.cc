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
