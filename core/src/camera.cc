#include "radcam/core/camera.h"

#include <cmath>

#include "radcam/core/error.h"
#include "radcam/core/format.h"

namespace radcam {

Distortion Distortion::FromList(const std::vector<double>& k) {
  if (k.size() < 4) return {};
  return {k[0], k[1], k[2], k[3], k.size() > 4 ? k[4] : 0.0};
}

void Distortion::ValidateList(const Validator& v, const std::string& key,
                              const std::vector<double>& k) {
  if (!k.empty() && k.size() != 4 && k.size() != 5) {
    v.Fail(key,
           " must list 4 or 5 coefficients (k1 k2 p1 p2 [k3]), got " + std::to_string(k.size()));
  }
}

CameraModel CameraModel::FromFocalLength(double focal_length_mm, double pixel_size_um, int width,
                                         int height) {
  if (!(focal_length_mm > 0) || !std::isfinite(focal_length_mm)) {
    throw Error("camera.focal_length_mm must be a positive number, got " +
                FormatNumber(focal_length_mm));
  }
  if (!(pixel_size_um > 0) || !std::isfinite(pixel_size_um)) {
    throw Error("camera.pixel_size_um must be a positive number, got " +
                FormatNumber(pixel_size_um));
  }
  CameraModel c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = focal_length_mm / (pixel_size_um * 1e-3);
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  c.Validate();
  return c;
}

Eigen::Matrix3d CameraModel::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

CameraModel CameraModel::Rescaled(int new_width, int new_height) const {
  Validate();
  if (new_width <= 0 || new_height <= 0) {
    throw Error("cannot rescale the camera to " + std::to_string(new_width) + "x" +
                std::to_string(new_height) + " pixels: both sides must be positive");
  }
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  CameraModel c = *this;
  c.width = new_width;
  c.height = new_height;
  c.fx = fx * sx;
  c.fy = fy * sy;
  c.cx = sx * (cx + 0.5) - 0.5;
  c.cy = sy * (cy + 0.5) - 0.5;
  return c;
}

bool CameraModel::IsValid(std::string* why) const {
  const Validator v("camera.");
  Validate(v);
  return v.Report(why);
}

void CameraModel::Validate(const Validator& v) const {
  if (width <= 0) return v.Fail("width", " must be > 0 pixels, got " + std::to_string(width));
  if (height <= 0) return v.Fail("height", " must be > 0 pixels, got " + std::to_string(height));
  const struct {
    const char* name;
    double value;
    bool positive;
  } fields[] = {{"fx", fx, true},
                {"fy", fy, true},
                {"cx", cx, false},
                {"cy", cy, false},
                {"distortion.k1", distortion.k1, false},
                {"distortion.k2", distortion.k2, false},
                {"distortion.p1", distortion.p1, false},
                {"distortion.p2", distortion.p2, false},
                {"distortion.k3", distortion.k3, false}};
  for (const auto& f : fields) {
    if (!std::isfinite(f.value))
      return v.Fail(f.name, " must be finite, got " + FormatNumber(f.value));
    if (f.positive && !(f.value > 0))
      return v.Fail(f.name, " must be > 0 pixels, got " + FormatNumber(f.value));
  }
}

void CameraModel::Validate() const {
  std::string why;
  if (!IsValid(&why)) throw Error(why);
}

}  // namespace radcam
