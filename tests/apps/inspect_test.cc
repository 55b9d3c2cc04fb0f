// radcam inspect --turn-deg: the detections through the turned extrinsic land where the
// homography K R K^-1 moves them in the image, computed here from the rig's camera alone.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../testing/process.h"
#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/dataset.h"
#include "radcam/core/rotation.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

class InspectTest : public test::TempDirTest {
 protected:
  static std::string Capture(const std::string& args, int* rc) {
    std::string out;
    *rc = test::Shell(RADCAM_BINARY " " + args, &out);
    return out;
  }
  static nlohmann::json Json(const std::string& args) {
    int rc = 0;
    const std::string out = Capture(args, &rc);
    EXPECT_EQ(rc, 0) << out;
    return nlohmann::json::parse(out.substr(out.find('{')));
  }
};

TEST_F(InspectTest, TurnedCameraMovesDetectionsByTheHomography) {
  const std::string data = test::MakeTinyDataset(dir_ / "tiny", 2, 30, 4);
  const nlohmann::json plain = Json("inspect " + data + " --frame f1 --json");
  const nlohmann::json turned = Json("inspect " + data + " --frame f1 --json --turn-deg 1,-2,0.5");
  const Eigen::Matrix3d K = Dataset::Open(data).rig(0).camera.Model().K();
  const Eigen::Matrix3d M = K * RotationFromTiltPanRoll({1, -2, 0.5}) * K.inverse();
  ASSERT_EQ(plain["detections"].size(), 30u);
  int compared = 0;
  for (std::size_t i = 0; i < 30; ++i) {
    const auto &a = plain["detections"][i], &b = turned["detections"][i];
    if (!a["in_image"].get<bool>()) continue;
    const Eigen::Vector3d moved =
        M * Eigen::Vector3d(a["u"].get<double>(), a["v"].get<double>(), 1.0);
    EXPECT_NEAR(b["u"].get<double>(), moved.x() / moved.z(), 1e-6) << "detection " << i;
    EXPECT_NEAR(b["v"].get<double>(), moved.y() / moved.z(), 1e-6) << "detection " << i;
    ++compared;
  }
  EXPECT_GT(compared, 10);
  int rc = 0;
  const fs::path png = dir_ / "turned.png";
  Capture("inspect " + data + " --frame f1 --overlay " + png.string() + " --turn-deg 1,-2,0.5",
          &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(fs::exists(png));
  EXPECT_NE(Capture("inspect " + data + " --frame f1 --turn-deg 1,2,3", &rc)
                .find("--turn-deg needs --overlay or --json"),
            std::string::npos);
  EXPECT_EQ(rc, 2);
  Capture("inspect " + data + " --frame f1 --json --turn-deg 1,2", &rc);
  EXPECT_EQ(rc, 2);
}

}  // namespace
}  // namespace radcam
