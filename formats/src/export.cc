#include "radcam/formats/export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "export_internal.h"
#include "radcam/core/csv.h"
#include "radcam/core/error.h"
#include "radcam/core/png.h"
#include "radcam/core/projection.h"
#include "radcam/core/rigid.h"
#include "radcam/formats/extrinsic_file.h"

namespace radcam {

namespace fs = std::filesystem;

cv::Mat UndistortToSameK(const cv::Mat& raw, const CameraModel& camera) {
  cv::Mat map(raw.rows, raw.cols, CV_32FC2);
  for (int v = 0; v < raw.rows; ++v) {
    for (int u = 0; u < raw.cols; ++u) {
      const Eigen::Vector2d n((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
      const Eigen::Vector2d d = Distort(camera.distortion, n);
      map.at<cv::Vec2f>(v, u) = {static_cast<float>(camera.fx * d.x() + camera.cx),
                                 static_cast<float>(camera.fy * d.y() + camera.cy)};
    }
  }
  cv::Mat out;
  cv::remap(raw, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

ExportSummary ExportWhole(const std::string& out_folder,
                          const std::function<ExportSummary(const fs::path& tmp)>& write) {
  const fs::path out(out_folder);
  if (fs::exists(out)) throw Error(out_folder + ": already exists; export into a new folder");
  const fs::path tmp = out_folder + ".partial";
  ExportSummary summary;
  try {
    fs::remove_all(tmp);
    summary = write(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec)
    throw Error(out_folder + ": cannot move the finished export from " + tmp.string() +
                " into place: " + ec.message());
  return summary;
}

namespace {

const char* KittiClass(VehicleClass c) {
  switch (c) {
    case VehicleClass::kCar:
      return "Car";
    case VehicleClass::kVan:
      return "Van";
    case VehicleClass::kTruck:
    case VehicleClass::kTruckTrailer:
      return "Truck";
    case VehicleClass::kBus:
      break;
  }
  return "Misc";  // KITTI has no bus class
}

double Wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// One KITTI object line per visible vehicle, in the camera frame (x right, y down, z forward):
// type truncated occluded alpha x0 y0 x1 y1 h w l x y z rotation_y.
std::string Labels(const FrameTruth& truth, const Eigen::Isometry3d& T_camera_world,
                   const CameraRecord& camera, std::size_t* objects) {
  std::string text;
  for (const TruthVehicle& v : truth.vehicles) {
    if (v.box_u0 < 0) continue;
    const Eigen::Vector3d loc = T_camera_world * v.centre_m;  // the footprint centre: bottom
    const double h = v.heading_deg * M_PI / 180;
    const Eigen::Vector3d forward =
        T_camera_world.linear() * Eigen::Vector3d(std::cos(h), std::sin(h), 0);
    const double ry = Wrap(std::atan2(-forward.z(), forward.x()));
    const double alpha = Wrap(ry - std::atan2(loc.x(), loc.z()));
    const bool at_border = v.box_u0 <= 0 || v.box_v0 <= 0 || v.box_u1 >= camera.width_px ||
                           v.box_v1 >= camera.height_px;
    const double truncated = at_border ? std::clamp(1 - v.visible_fraction, 0.0, 1.0) : 0.0;
    const int occluded = v.visible_fraction >= 0.8 ? 0 : v.visible_fraction >= 0.4 ? 1 : 2;
    char line[320];
    std::snprintf(line, sizeof(line),
                  "%s %.2f %d %.4f %.2f %.2f %.2f %.2f %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n",
                  KittiClass(v.vehicle_class), truncated, occluded, alpha, double(v.box_u0),
                  double(v.box_v0), double(v.box_u1 - 1), double(v.box_v1 - 1), v.height_m,
                  v.width_m, v.length_m, loc.x(), loc.y(), loc.z(), ry);
    text += line;
    ++*objects;
  }
  return text;
}

void Write(const fs::path& path, const std::string& bytes) {
  WriteFileAtomically(path.string(), bytes);
}

ExportSummary WriteKittiRadar(const Dataset& d, const fs::path& tmp) {
  for (const char* sub : {"image_2", "velodyne", "calib", "label_2"})
    fs::create_directories(tmp / sub);
  ExportSummary summary;
  bool distorted_noted = false, nan_noted = false;
  std::string index = "kitti_index,frame_id\n";
  for (std::size_t i = 0; i < d.frames().size(); ++i) {
    const FrameEntry& f = d.frames()[i];
    const RigRecord& rig = d.rig(f.rig_id);
    const CameraModel camera = rig.camera.Model();
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", i);
    index += std::string(name) + "," + f.id + "\n";

    cv::Mat image = d.ReadImage(f);
    CameraModel pinhole = camera;
    if (!camera.distortion.IsZero()) {
      image = UndistortToSameK(image, camera);
      pinhole.distortion = Distortion{};
      if (!distorted_noted) {
        summary.notes.push_back(
            "cameras with distortion: images undistorted to the same K (P2 has no distortion "
            "terms)");
        distorted_noted = true;
      }
    }
    const fs::path image_path = tmp / "image_2" / (std::string(name) + ".png");
    Write(image_path, EncodePng(image, image_path.string()));

    std::string bin;
    for (const RadarRecord& r : d.ReadRadar(f)) {
      auto finite = [&](double v) {
        if (std::isfinite(v)) return static_cast<float>(v);
        if (!nan_noted) {
          summary.notes.push_back("unmeasured RCS or radial velocity written as 0");
          nan_noted = true;
        }
        return 0.0f;
      };
      const float row[7] = {static_cast<float>(r.position_m.x()),
                            static_cast<float>(r.position_m.y()),
                            static_cast<float>(r.position_m.z()),
                            finite(r.rcs_dbsm),
                            finite(r.vr_mps),
                            finite(r.vr_mps),
                            0.0f};
      bin.append(reinterpret_cast<const char*>(row), sizeof(row));
      ++summary.detections;
    }
    Write(tmp / "velodyne" / (std::string(name) + ".bin"), bin);
    Write(tmp / "calib" / (std::string(name) + ".txt"),
          FormatExtrinsic(ToRigidTransform(rig.T_camera_radar, "T_camera_radar"),
                          ExtrinsicFormat::kKitti, &pinhole));
    std::string labels;
    if (!f.truth.empty() && d.info().source == DatasetSource::kSynthetic) {
      const Eigen::Isometry3d T_camera_world =
          ToRigidTransform(rig.T_world_camera, "T_world_camera").inverse();
      labels = Labels(d.ReadTruth(f), T_camera_world, rig.camera, &summary.objects);
    }
    Write(tmp / "label_2" / (std::string(name) + ".txt"), labels);
    ++summary.frames;
  }
  Write(tmp / "index.csv", index);
  return summary;
}

}  // namespace

ExportSummary ExportKittiRadar(const Dataset& d, const std::string& out_folder) {
  return ExportWhole(out_folder, [&](const fs::path& tmp) { return WriteKittiRadar(d, tmp); });
}

}  // namespace radcam
