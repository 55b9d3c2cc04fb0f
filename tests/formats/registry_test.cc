// The one registry of formats (formats/registry.h): every name it lists reaches its own importer
// or exporter, an unknown one is refused naming the known ones.

#include "radcam/formats/registry.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/error.h"

namespace radcam {
namespace {

class RegistryTest : public test::TempDirTest {};

TEST_F(RegistryTest, EveryImporterItListsIsReachedAndUnknownOnesAreNamed) {
  ASSERT_EQ(Names(Importers()).size(), 4u);
  for (const std::string& name : Names(Importers())) {
    // An empty source folder: the importer's own error (it names what is missing), not the
    // registry's "unknown format".
    const std::filesystem::path src = dir_ / ("empty-" + name);
    std::filesystem::create_directories(src);
    try {
      Import(name, src.string(), (dir_ / ("out-" + name)).string(), ImportRequest{});
      FAIL() << name << " imported an empty folder";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find("unknown format"), std::string::npos)
          << name << ": " << e.what();
    }
  }
  try {
    Import("vod", dir_.string(), (dir_ / "x").string(), ImportRequest{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("known: kitti-radar, pjlab-ars408, nuscenes, aimotive"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(RegistryTest, EveryExporterItListsWritesItsLayout) {
  const Dataset d = Dataset::Open(test::MakeTinyDataset(dir_ / "data", 2, 10, 1));
  for (const std::string& name : Names(Exporters())) {
    const std::string out = (dir_ / ("out-" + name)).string();
    const ExportSummary s = Export(name, d, out);
    EXPECT_EQ(s.frames, 2u) << name;
    EXPECT_TRUE(std::filesystem::is_directory(out)) << name;
  }
  EXPECT_THROW(Export("kitti", d, (dir_ / "x").string()), Error);
  EXPECT_EQ(Names(ExtrinsicForms()),
            (std::vector<std::string>{"radcam", "opencv", "kitti", "ros"}));
}

// Part of a recording (import --frames FIRST-LAST): those frames in the dataset's order, the
// others' files gone; a range past the recording's end is named and leaves nothing behind.
TEST_F(RegistryTest, APartOfARecordingKeepsThoseFramesOnly) {
  const Dataset d = Dataset::Open(test::MakeTinyDataset(dir_ / "data", 5, 10, 1));
  const std::string kitti = (dir_ / "kitti").string();
  Export("kitti-radar", d, kitti);
  const Dataset whole = [&] {
    Import("kitti-radar", kitti, (dir_ / "whole").string(), ImportRequest{});
    return Dataset::Open((dir_ / "whole").string());
  }();
  ASSERT_EQ(whole.frames().size(), 5u);
  ImportRequest r;
  r.first_frame = 2;
  r.last_frame = 3;
  const std::string part = (dir_ / "part").string();
  const ImportSummary s = Import("kitti-radar", kitti, part, r);
  EXPECT_EQ(s.frames, 2u);
  const Dataset p = Dataset::Open(part);
  ASSERT_EQ(p.frames().size(), 2u);
  EXPECT_EQ(p.frames()[0].id, whole.frames()[1].id);
  EXPECT_EQ(p.frames()[1].id, whole.frames()[2].id);
  std::size_t detections = 0, images = 0;
  for (const FrameEntry& f : p.frames()) detections += p.ReadRadar(f).size();
  EXPECT_EQ(s.detections, detections);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(part) / "images"))
    images += e.is_regular_file();
  EXPECT_EQ(images, 2u) << "the other frames' images are not kept";
  r.first_frame = 4;
  r.last_frame = 9;
  try {
    Import("kitti-radar", kitti, (dir_ / "past").string(), r);
    FAIL() << "frames past the end were imported";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "import --frames 4-9: the recording has 5 frames");
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "past"));
  r.first_frame = 3;
  r.last_frame = 2;
  EXPECT_THROW(Import("kitti-radar", kitti, (dir_ / "backwards").string(), r), Error);
}

}  // namespace
}  // namespace radcam
