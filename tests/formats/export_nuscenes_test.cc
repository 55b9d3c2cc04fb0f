#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/error.h"
#include "radcam/formats/export.h"
#include "radcam/formats/import.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

class ExportNuscenesTest : public test::TempDirTest {
 protected:
  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

// A sweep without detections is the devkit's one NaN point, which the importer reads as empty;
// a recorded dataset (no episode, no truth) is one scene with no boxes.
TEST_F(ExportNuscenesTest, EmptySweepsAreOneNanPointAndReadBackEmpty) {
  const std::string src = test::MakeTinyDataset(dir_ / "src", 3, 0, 1);
  const ExportSummary s = ExportNuscenes(Dataset::Open(src), (dir_ / "nusc").string());
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.detections, 0u);
  EXPECT_EQ(s.objects, 0u);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_EQ(s.notes[0], "sweeps without detections written as one NaN point");
  int pcds = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "nusc" / "samples" / "RADAR_FRONT")) {
    const std::string bytes = Read(e.path());
    EXPECT_NE(bytes.find("\nWIDTH 1\n"), std::string::npos);
    EXPECT_EQ(bytes.size(), bytes.find("DATA binary\n") + 12 + 2 * 43u);  // the point, padding
    EXPECT_TRUE(ParseNuscenesRadarPcd(bytes, e.path().string(), true).empty());
    ++pcds;
  }
  EXPECT_EQ(pcds, 3);
  const auto scenes = nlohmann::json::parse(Read(dir_ / "nusc" / "v1.0-mini" / "scene.json"));
  ASSERT_EQ(scenes.size(), 1u);
  EXPECT_EQ(scenes[0]["name"], "radcam-recorded");
  EXPECT_EQ(scenes[0]["nbr_samples"], 3);
  EXPECT_TRUE(
      nlohmann::json::parse(Read(dir_ / "nusc" / "v1.0-mini" / "sample_annotation.json")).empty());
}

// The same dataset gives the same export, byte for byte (tokens are hashes of radcam's names).
TEST_F(ExportNuscenesTest, ExportsAreDeterministic) {
  const std::string src = test::MakeTinyDataset(dir_ / "src", 2, 30, 1);
  ExportNuscenes(Dataset::Open(src), (dir_ / "a").string());
  ExportNuscenes(Dataset::Open(src), (dir_ / "b").string());
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "a")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir_ / "a");
    EXPECT_EQ(Read(e.path()), Read(dir_ / "b" / rel)) << rel;
  }
  EXPECT_THROW(ExportNuscenes(Dataset::Open(src), (dir_ / "a").string()), Error);
}

}  // namespace
}  // namespace radcam
