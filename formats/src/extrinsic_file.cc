#include "radcam/formats/extrinsic_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <yaml-cpp/yaml.h>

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

namespace {

Eigen::Isometry3d Rigid(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                        const std::string& what) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = R;
  M.topRightCorner<3, 1>() = t;
  return ToRigidTransform(M, what);
}

double Finite(const YAML::Node& node, const std::string& what) {
  if (!node || !node.IsScalar()) throw Error(what + " is missing or not a number");
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(what + " is not a number: '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) throw Error(what + " is not finite");
  return v;
}

Eigen::Isometry3d FromKitti(const std::string& text, const std::string& name) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("Tr_velo_to_cam:", 0) != 0) continue;
    std::istringstream in(line.substr(15));
    double v[12];
    for (int i = 0; i < 12; ++i) {
      std::string word;
      if (!(in >> word)) {
        throw Error(name + ": kitti form: Tr_velo_to_cam has " + std::to_string(i) +
                    " numbers, not 12");
      }
      char* end = nullptr;
      v[i] = std::strtod(word.c_str(), &end);
      if (end == word.c_str() || *end != 0 || !std::isfinite(v[i])) {
        throw Error(name + ": kitti form: Tr_velo_to_cam number " + std::to_string(i + 1) +
                    " is not a finite number: '" + word + "'");
      }
    }
    Eigen::Matrix3d R;
    R << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    return Rigid(R, Eigen::Vector3d(v[3], v[7], v[11]), name + ": kitti form: Tr_velo_to_cam");
  }
  throw Error(name + ": kitti form: no Tr_velo_to_cam line");
}

// OpenCV's FileStorage YAML, read here rather than by cv::FileStorage: an answer file comes from
// outside, and FileStorage allocates whatever rows x cols a hostile header asks for.
Eigen::MatrixXd OpenCvMatrix(const YAML::Node& node, int rows, int cols, const std::string& what) {
  if (!node || !node.IsMap()) throw Error(what + " is missing or not an opencv-matrix");
  for (const auto& [key, want] : {std::pair{"rows", rows}, std::pair{"cols", cols}}) {
    const YAML::Node n = node[key];
    int got = -1;
    try {
      got = n && n.IsScalar() ? n.as<int>() : -1;
    } catch (const YAML::Exception&) {
    }
    if (got != want) {
      throw Error(what + "." + key + " must be " + std::to_string(want) + ", got '" +
                  (n && n.IsScalar() ? n.Scalar() : std::string("?")) + "'");
    }
  }
  const YAML::Node data = node["data"];
  if (!data || !data.IsSequence() || data.size() != static_cast<std::size_t>(rows * cols)) {
    throw Error(what + ".data must hold " + std::to_string(rows * cols) + " numbers");
  }
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows * cols; ++i) {
    m(i / cols, i % cols) = Finite(data[i], what + ".data[" + std::to_string(i) + "]");
  }
  return m;
}

Eigen::Isometry3d FromOpenCv(std::string text, const std::string& name) {
  // FileStorage's "%YAML:1.0" is no YAML directive yaml-cpp takes: drop that first line.
  if (text.rfind("%YAML", 0) == 0) {
    const std::size_t eol = text.find('\n');
    text = eol == std::string::npos ? std::string() : text.substr(eol + 1);
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(name + ":" + std::to_string(e.mark.line + 2) + ": opencv form: not YAML: " + e.msg);
  }
  if (!root.IsMap()) throw Error(name + ": opencv form: needs R (3x3) and T (3x1)");
  try {
    const Eigen::Matrix3d R = OpenCvMatrix(root["R"], 3, 3, name + ": opencv form: R");
    const Eigen::Vector3d t = OpenCvMatrix(root["T"], 3, 1, name + ": opencv form: T");
    return Rigid(R, t, name + ": opencv form: R, T");
  } catch (const YAML::Exception& e) {
    throw Error(name + ": opencv form: " + e.msg);
  }
}

Eigen::Isometry3d FromYaml(const YAML::Node& root, const std::string& name, ExtrinsicFormat* form) {
  if (root["T_camera_radar"]) {
    *form = ExtrinsicFormat::kRadcam;
    const YAML::Node rows = root["T_camera_radar"];
    if (!rows.IsSequence() || rows.size() != 4) {
      throw Error(name + ": radcam form: T_camera_radar must be 4 rows of 4 numbers");
    }
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      if (!rows[r].IsSequence() || rows[r].size() != 4) {
        throw Error(name + ": radcam form: T_camera_radar row " + std::to_string(r + 1) +
                    " must be 4 numbers");
      }
      for (int c = 0; c < 4; ++c) {
        M(r, c) = Finite(rows[r][c], name + ": radcam form: T_camera_radar[" + std::to_string(r) +
                                         "][" + std::to_string(c) + "]");
      }
    }
    return ToRigidTransform(M, name + ": radcam form: T_camera_radar");
  }
  if (root["transform"]) {
    *form = ExtrinsicFormat::kRos;
    const YAML::Node t = root["transform"]["translation"], q = root["transform"]["rotation"];
    const std::string at = name + ": ros form: transform.";
    const Eigen::Vector3d translation(Finite(t["x"], at + "translation.x"),
                                      Finite(t["y"], at + "translation.y"),
                                      Finite(t["z"], at + "translation.z"));
    Eigen::Quaterniond rotation(
        Finite(q["w"], at + "rotation.w"), Finite(q["x"], at + "rotation.x"),
        Finite(q["y"], at + "rotation.y"), Finite(q["z"], at + "rotation.z"));
    if (std::abs(rotation.norm() - 1.0) > 1e-3) {
      throw Error(at + "rotation is not a unit quaternion (norm " + Num(rotation.norm()) + ")");
    }
    rotation.normalize();
    return Rigid(rotation.toRotationMatrix(), translation, at + "rotation");
  }
  throw Error(name +
              ": neither T_camera_radar (radcam), R and T (opencv), transform (ros) nor "
              "Tr_velo_to_cam (kitti)");
}

}  // namespace

Eigen::Isometry3d ParseExtrinsicAnyForm(const std::string& text, const std::string& name,
                                        ExtrinsicFormat* form) {
  ExtrinsicFormat unused;
  if (!form) form = &unused;
  if (text.find("Tr_velo_to_cam:") != std::string::npos) {
    *form = ExtrinsicFormat::kKitti;
    return FromKitti(text, name);
  }
  if (text.find("opencv-matrix") != std::string::npos) {
    *form = ExtrinsicFormat::kOpenCv;
    return FromOpenCv(text, name);
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(name + ":" + std::to_string(e.mark.line + 1) + ": not YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    throw Error(name + ": not an extrinsic in any form radcam reads (radcam, opencv, kitti, ros)");
  }
  try {
    return FromYaml(root, name, form);
  } catch (const YAML::Exception& e) {
    throw Error(name + ": " + e.msg);
  }
}

}  // namespace radcam
