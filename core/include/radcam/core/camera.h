#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "radcam/core/validator.h"

namespace radcam {

// OpenCV's five-parameter model (k1 k2 p1 p2 k3) on normalised image coordinates.
struct Distortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;

  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }

  // From a list in OpenCV's order as files hold it: k1 k2 p1 p2 [k3] (k3 = 0 when 4 are given),
  // empty for none. The scenario's camera and the dataset's camera both read it this way. Call
  // ValidateList first.
  static Distortion FromList(const std::vector<double>& k);
  // "KEY must list 4 or 5 coefficients (k1 k2 p1 p2 [k3]), got N" unless k has 0, 4 or 5 values.
  static void ValidateList(const Validator& v, const std::string& key,
                           const std::vector<double>& k);
};

// A pinhole camera with optional distortion. Pixel convention (OpenCV's): the centre of pixel
// (i, j) is at u = i, v = j, so the image spans [-0.5, width - 0.5) horizontally.
struct CameraModel {
  int width = 1920;    // pixels
  int height = 1200;   // pixels
  double fx = 4266.0;  // pixels (25 mm lens on 5.86 um pixels)
  double fy = 4266.0;  // pixels
  double cx = 959.5;   // pixels
  double cy = 599.5;   // pixels
  Distortion distortion;

  // Focal length in millimetres and pixel pitch in micrometres, principal point at the image
  // centre ((width - 1) / 2, (height - 1) / 2).
  static CameraModel FromFocalLength(double focal_length_mm, double pixel_size_um, int width,
                                     int height);

  Eigen::Matrix3d K() const;

  // The same camera seen through an image resized to new_width x new_height (as cv::resize does
  // it: pixel centres map as u' = s (u + 0.5) - 0.5), so a point projects onto the pixel the
  // resized image shows it at. Distortion, defined on normalised coordinates, is unchanged.
  CameraModel Rescaled(int new_width, int new_height) const;

  // Positive size and focal lengths, finite values. Otherwise false with *why naming the field
  // and its value.
  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;
  // Throws radcam::Error with the IsValid message.
  void Validate() const;
};

}  // namespace radcam
