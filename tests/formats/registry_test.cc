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

}  // namespace
}  // namespace radcam
