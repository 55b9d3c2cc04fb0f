#include "radcam/formats/extrinsic_file.h"

#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "../testing/eigen.h"
#include "radcam/core/error.h"
#include "radcam/core/rotation.h"
#include "radcam/formats/import.h"

namespace radcam {
namespace {

Eigen::Isometry3d SomeExtrinsic() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotationFromTiltPanRoll({-84.5, 1.5, 0.3});
  T.translation() = Eigen::Vector3d(0.7, 0.43, -0.02);
  return T;
}

// OpenCV itself reads the file back.
GTEST_TEST(ExtrinsicFile, OpenCvFileStorageReadsRAndT) {
  const Eigen::Isometry3d T = SomeExtrinsic();
  const std::string text = FormatExtrinsic(T, ExtrinsicFormat::kOpenCv);
  cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  cv::Mat R, t;
  fs["R"] >> R;
  fs["T"] >> t;
  ASSERT_EQ(R.rows, 3);
  ASSERT_EQ(R.cols, 3);
  ASSERT_EQ(t.rows, 3);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(t.at<double>(r), T.translation()(r));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(R.at<double>(r, c), T.linear()(r, c));
  }
}

// radcam's KITTI reader (written to View-of-Delft's files) reads back P2 and Tr_velo_to_cam.
GTEST_TEST(ExtrinsicFile, KittiCalibReadsBackWithItsCamera) {
  const Eigen::Isometry3d T = SomeExtrinsic();
  const CameraModel camera = CameraModel::FromFocalLength(25, 5.86, 1920, 1200).Rescaled(240, 150);
  const std::string text = FormatExtrinsic(T, ExtrinsicFormat::kKitti, &camera);
  EXPECT_NE(text.find("\nR0_rect: 1 0 0 0 1 0 0 0 1\n"), std::string::npos) << text;
  std::vector<std::string> notes;
  const KittiCalibration c = ParseKittiCalibration(text, "calib.txt", &notes);
  EXPECT_TRUE(test::MatricesNear(c.K, camera.K(), 1e-12));
  EXPECT_TRUE(test::MatricesNear(c.T_camera_radar, T.matrix(), 1e-12));
  EXPECT_THROW(FormatExtrinsic(T, ExtrinsicFormat::kKitti), Error);  // no camera
}

// The ROS form parsed with nothing but the TransformStamped field names.
GTEST_TEST(ExtrinsicFile, RosTransformHoldsTheRadarInTheCameraFrame) {
  const Eigen::Isometry3d T = SomeExtrinsic();
  const std::string text = FormatExtrinsic(T, ExtrinsicFormat::kRos);
  // The fields by name (sscanf, not std::regex: GCC 12 warns inside <regex> under ASan).
  double x, y, z, qx, qy, qz, qw;
  const std::size_t at_t = text.find("translation: {"), at_r = text.find("rotation: {");
  ASSERT_NE(at_t, std::string::npos) << text;
  ASSERT_NE(at_r, std::string::npos) << text;
  ASSERT_EQ(std::sscanf(text.c_str() + at_t, "translation: {x: %lf, y: %lf, z: %lf}", &x, &y, &z),
            3);
  ASSERT_EQ(std::sscanf(text.c_str() + at_r, "rotation: {x: %lf, y: %lf, z: %lf, w: %lf}", &qx, &qy,
                        &qz, &qw),
            4);
  EXPECT_NE(text.find("header:\n  frame_id: camera\nchild_frame_id: radar\n"), std::string::npos);
  const Eigen::Vector3d t(x, y, z);
  const Eigen::Quaterniond rq(qw, qx, qy, qz);
  EXPECT_NEAR(rq.norm(), 1.0, 1e-15);
  // A point of the radar frame lands where T puts it.
  const Eigen::Vector3d p_radar(80, -3, 0.5);
  EXPECT_LT((rq * p_radar + t - T * p_radar).norm(), 1e-12);
}

GTEST_TEST(ExtrinsicFile, RadcamFormHoldsTheMatrix) {
  const std::string text = FormatExtrinsic(SomeExtrinsic(), ExtrinsicFormat::kRadcam);
  EXPECT_EQ(text.rfind("# radar points into the camera frame", 0), 0u) << text;
  EXPECT_NE(text.find("T_camera_radar:\n  - ["), std::string::npos) << text;
  EXPECT_NE(text.find("\n  - [0, 0, 0, 1]\n"), std::string::npos) << text;
}

// What calibrate writes in radcam's form, calibrate --extrinsic reads back to the same transform
// (17 digits); a matrix that is not rigid, a missing key and an unknown one are named by file,
// line and key.
GTEST_TEST(ExtrinsicFile, RadcamFormReadsBackAndItsErrorsAreNamed) {
  const Eigen::Isometry3d T = SomeExtrinsic();
  const Eigen::Isometry3d back =
      ParseExtrinsicFile(FormatExtrinsic(T, ExtrinsicFormat::kRadcam), "x.yaml");
  EXPECT_LT((back.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  auto error = [](const std::string& yaml) {
    try {
      ParseExtrinsicFile(yaml, "x.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("T_camera_radar: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n")
                .rfind("x.yaml:1: T_camera_radar", 0),
            0u);
  EXPECT_EQ(error("other: 1\n").rfind("x.yaml", 0), 0u) << error("other: 1\n");
  EXPECT_NE(error("other: 1\n").find("T_camera_radar"), std::string::npos) << error("other: 1\n");
}

// An outside calibrator's answer (radcam score) in every form reads back to the transform
// written; a hostile OpenCV header (the fuzzer's finding F4: "cols: s", which cv::FileStorage
// turned into a 48 GiB allocation) and a wrong shape are errors naming the form and the field.
GTEST_TEST(ExtrinsicFile, AnswersInAnyFormReadBackAndBadOnesAreNamed) {
  const Eigen::Isometry3d T = SomeExtrinsic();
  const CameraModel camera = CameraModel::FromFocalLength(25, 5.86, 1920, 1200);
  for (const ExtrinsicFormat f : {ExtrinsicFormat::kRadcam, ExtrinsicFormat::kOpenCv,
                                  ExtrinsicFormat::kKitti, ExtrinsicFormat::kRos}) {
    ExtrinsicFormat seen = ExtrinsicFormat::kRadcam;
    const Eigen::Isometry3d back =
        ParseExtrinsicAnyForm(FormatExtrinsic(T, f, &camera), "answer", &seen);
    EXPECT_EQ(seen, f);
    EXPECT_TRUE(back.matrix().isApprox(T.matrix(), 1e-12)) << static_cast<int>(f);
  }
  auto error = [](const std::string& text) {
    try {
      ParseExtrinsicAnyForm(text, "answer.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string hostile =
      "%YAML:1.0\n---\nR: !!opencv-matrix\n   rows: 3\n   cols: s\n   dt: d\n"
      "   data: [ 1, 0, 0 ]\n";
  EXPECT_NE(error(hostile).find("answer.yaml: opencv form: R.cols must be 3, got 's'"),
            std::string::npos)
      << error(hostile);
  std::string short_t = FormatExtrinsic(T, ExtrinsicFormat::kOpenCv);
  short_t.replace(short_t.rfind("rows: 3"), 7, "rows: 2");
  EXPECT_NE(error(short_t).find("opencv form: T.rows must be 3"), std::string::npos)
      << error(short_t);
  EXPECT_NE(error("Tr_velo_to_cam: 1 2 3\n").find("kitti form: Tr_velo_to_cam has 3 numbers"),
            std::string::npos);
  EXPECT_NE(error("transform: {translation: {x: 0, y: 0, z: 0}, rotation: {x: 0, y: 0, z: 0, "
                  "w: 2}}\n")
                .find("not a unit quaternion"),
            std::string::npos);
  EXPECT_NE(error("hello\n").find("not an extrinsic in any form"), std::string::npos);
}

}  // namespace
}  // namespace radcam
