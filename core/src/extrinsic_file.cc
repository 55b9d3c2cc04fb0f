#include "radcam/core/extrinsic_file.h"

#include <cstdio>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/rigid.h"

namespace radcam {
namespace {

// Enough digits that a double read back is the double written.
std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return buffer;
}

}  // namespace

const std::vector<std::pair<ExtrinsicFormat, std::string_view>>& EnumNames(ExtrinsicFormat) {
  static const std::vector<std::pair<ExtrinsicFormat, std::string_view>> names = {
      {ExtrinsicFormat::kRadcam, "radcam"},
      {ExtrinsicFormat::kOpenCv, "opencv"},
      {ExtrinsicFormat::kKitti, "kitti"},
      {ExtrinsicFormat::kRos, "ros"}};
  return names;
}

std::string FormatExtrinsic(const Eigen::Isometry3d& T, ExtrinsicFormat format,
                            const CameraModel* camera) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  std::ostringstream out;
  switch (format) {
    case ExtrinsicFormat::kRadcam: {
      out << "# radar points into the camera frame (metres): x_camera = T_camera_radar x_radar\n"
          << "T_camera_radar:\n";
      const Eigen::Matrix4d M = T.matrix();
      for (int r = 0; r < 4; ++r) {
        out << "  - [";
        for (int c = 0; c < 4; ++c) out << (c ? ", " : "") << Num(M(r, c));
        out << "]\n";
      }
      break;
    }
    case ExtrinsicFormat::kOpenCv: {
      cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
      cv::Mat Rm, tm;
      cv::eigen2cv(R, Rm);
      cv::eigen2cv(t, tm);
      fs.writeComment("radar to camera: x_camera = R x_radar + T, metres");
      fs << "R" << Rm << "T" << tm;
      out << fs.releaseAndGetString();
      break;
    }
    case ExtrinsicFormat::kKitti: {
      if (!camera) throw Error("the kitti form needs the camera (P2)");
      const Eigen::Matrix3d& K = camera->K();
      out << "P2:";
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) out << " " << Num(c < 3 ? K(r, c) : 0.0);
      }
      out << "\nR0_rect: 1 0 0 0 1 0 0 0 1\nTr_velo_to_cam:";
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) out << " " << Num(c < 3 ? R(r, c) : t(r));
      }
      out << "\n";
      break;
    }
    case ExtrinsicFormat::kRos: {
      const Eigen::Quaterniond q(R);
      out << "# geometry_msgs/TransformStamped: the radar frame in the camera's optical frame.\n"
          << "# ros2 run tf2_ros static_transform_publisher --x " << Num(t.x()) << " --y "
          << Num(t.y()) << " --z " << Num(t.z()) << " --qx " << Num(q.x()) << " --qy " << Num(q.y())
          << " --qz " << Num(q.z()) << " --qw " << Num(q.w())
          << " --frame-id camera --child-frame-id radar\n"
          << "header:\n  frame_id: camera\nchild_frame_id: radar\ntransform:\n"
          << "  translation: {x: " << Num(t.x()) << ", y: " << Num(t.y()) << ", z: " << Num(t.z())
          << "}\n  rotation: {x: " << Num(q.x()) << ", y: " << Num(q.y()) << ", z: " << Num(q.z())
          << ", w: " << Num(q.w()) << "}\n";
      break;
    }
  }
  return out.str();
}

namespace {

struct ExtrinsicYaml {
  Eigen::Matrix4d T_camera_radar = Eigen::Matrix4d::Zero();
  template <class A>
  void Serialize(A* a) {
    a->Required("T_camera_radar");
    a->Visit("T_camera_radar", &T_camera_radar);
  }
};

}  // namespace

Eigen::Isometry3d ParseExtrinsicFile(const std::string& yaml, const std::string& name) {
  const ConfigDocument doc = ConfigDocument::FromString(yaml, name);
  ExtrinsicYaml f;
  doc.Read(&f);
  try {
    return ToRigidTransform(f.T_camera_radar, "T_camera_radar");
  } catch (const Error& e) {
    throw Error(doc.OriginOf("T_camera_radar") + ": " + e.what());
  }
}

}  // namespace radcam
