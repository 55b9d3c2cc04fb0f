#include "radcam/refine/motion_pan.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/error.h"
#include "radcam/core/format.h"

namespace radcam::refine {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double Wrap(double deg) { return std::remainder(deg, 360.0); }

// The direction's angle about the camera's y axis: x right, z ahead.
double PanOf(const Eigen::Vector3d& v) { return std::atan2(v.x(), v.z()) * kRadToDeg; }

struct Features {
  std::vector<cv::KeyPoint> points;
  cv::Mat descriptors;
};

Features Detect(const cv::Mat& bgr, const MotionPanOptions& o) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  Features f;
  cv::SIFT::create(o.features)->detectAndCompute(grey, cv::noArray(), f.points, f.descriptors);
  return f;
}

// Matches of a to b through the ratio test, undistorted to the pinhole of `camera`.
void Match(const Features& a, const Features& b, const CameraModel& camera,
           const MotionPanOptions& o, std::vector<cv::Point2f>* pa, std::vector<cv::Point2f>* pb) {
  if (a.descriptors.rows < 2 || b.descriptors.rows < 2) return;
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher().knnMatch(a.descriptors, b.descriptors, knn, 2);
  for (const auto& m : knn) {
    if (m.size() == 2 && m[0].distance < o.match_ratio * m[1].distance) {
      pa->push_back(a.points[m[0].queryIdx].pt);
      pb->push_back(b.points[m[0].trainIdx].pt);
    }
  }
  if (camera.distortion.IsZero() || pa->empty()) return;
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const Distortion& k = camera.distortion;
  const std::vector<double> coefficients = {k.k1, k.k2, k.p1, k.p2, k.k3};
  cv::undistortPoints(*pa, *pa, K, coefficients, cv::noArray(), K);
  cv::undistortPoints(*pb, *pb, K, coefficients, cv::noArray(), K);
}

// `direction`: the camera's direction of travel at a, in a's frame. Between two frames it goes
// along the chord of its arc, which on a turn lies half the turn ahead of the direction it moved
// in at a: turned back by that half. `turn_rad`: how the camera turned from a to b (axis times
// angle, radians, in a's frame).
bool TravelFromMatches(const std::vector<cv::Point2f>& pa, const std::vector<cv::Point2f>& pb,
                       const CameraModel& camera, const MotionPanOptions& o,
                       Eigen::Vector3d* direction, Eigen::Vector3d* turn_rad, int* inliers) {
  if (static_cast<int>(pa.size()) < o.min_matches) return false;
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat mask;
  const cv::Mat E = cv::findEssentialMat(pa, pb, K, cv::RANSAC, 0.999, o.ransac_px, mask);
  if (E.rows != 3 || E.cols != 3) return false;  // several solutions or none: degenerate
  cv::Mat R, t;
  *inliers = cv::recoverPose(E, pa, pb, K, R, t, mask);
  if (*inliers < o.min_matches) return false;
  // x_b = R x_a + t: b's centre in a's frame is -R^T t, the way the camera went.
  Eigen::Matrix3d Re;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Re(i, j) = R.at<double>(i, j);
  const Eigen::Vector3d te(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  const Eigen::AngleAxisd a_to_b(Re);  // maps a's coordinates into b's: the turn's inverse
  const Eigen::Vector3d chord = (-Re.transpose() * te).normalized();
  *direction = Eigen::AngleAxisd(a_to_b.angle() / 2, a_to_b.axis()) * chord;
  *turn_rad = -a_to_b.angle() * a_to_b.axis();
  return true;
}

}  // namespace

bool MotionPanOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& text) {
    if (why) *why = "motion pan: " + text;
    return false;
  };
  if (features < 100) return fail("features = " + std::to_string(features) + " must be >= 100");
  if (!(match_ratio > 0 && match_ratio < 1))
    return fail("match_ratio = " + FormatNumber(match_ratio) + " must lie in (0, 1)");
  if (!(ransac_px > 0)) return fail("ransac_px = " + FormatNumber(ransac_px) + " must be > 0");
  if (min_matches < 8)
    return fail("min_matches = " + std::to_string(min_matches) + " must be >= 8");
  if (!(max_turn_deg > 0))
    return fail("max_turn_deg = " + FormatNumber(max_turn_deg) + " must be > 0");
  if (!(max_gap_s > 0)) return fail("max_gap_s = " + FormatNumber(max_gap_s) + " must be > 0");
  if (!(min_speed_mps > 0))
    return fail("min_speed_mps = " + FormatNumber(min_speed_mps) + " must be > 0");
  if (!(inlier_mps > 0)) return fail("inlier_mps = " + FormatNumber(inlier_mps) + " must be > 0");
  if (min_stationary < 3)
    return fail("min_stationary = " + std::to_string(min_stationary) + " must be >= 3");
  return true;
}

bool RadarVelocity(const std::vector<RadarRecord>& scan, const MotionPanOptions& o,
                   Eigen::Vector2d* velocity_mps, int* stationary) {
  std::vector<Eigen::Vector2d> u;  // lines of sight, unit, in the radar's x-y plane
  std::vector<double> rate;
  for (const RadarRecord& r : scan) {
    const Eigen::Vector2d xy = r.position_m.head<2>();
    if (!std::isfinite(r.vr_mps) || xy.norm() < 0.5) continue;
    u.push_back(xy.normalized());
    rate.push_back(r.vr_mps);
  }
  const int n = static_cast<int>(u.size());
  if (n < o.min_stationary) return false;
  // rate_i = -u_i . v: two detections fix v; keep the v most agree with.
  auto agreeing = [&](const Eigen::Vector2d& v, std::vector<int>* which) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(rate[i] + u[i].dot(v)) < o.inlier_mps) {
        ++count;
        if (which) which->push_back(i);
      }
    }
    return count;
  };
  int best = 0;
  Eigen::Vector2d best_v = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      Eigen::Matrix2d A;
      A.row(0) = -u[i].transpose();
      A.row(1) = -u[j].transpose();
      if (std::abs(A.determinant()) < 0.05) continue;  // nearly the same line of sight
      const Eigen::Vector2d v = A.inverse() * Eigen::Vector2d(rate[i], rate[j]);
      const int c = agreeing(v, nullptr);
      if (c > best) best = c, best_v = v;
    }
  }
  if (best < o.min_stationary) return false;
  std::vector<int> which;
  agreeing(best_v, &which);
  Eigen::MatrixXd A(which.size(), 2);
  Eigen::VectorXd b(which.size());
  for (std::size_t k = 0; k < which.size(); ++k) {
    A.row(k) = -u[which[k]].transpose();
    b(k) = rate[which[k]];
  }
  *velocity_mps = A.colPivHouseholderQr().solve(b);
  if (stationary) *stationary = static_cast<int>(which.size());
  return true;
}

bool CameraTravel(const cv::Mat& a, const cv::Mat& b, const CameraModel& camera,
                  const MotionPanOptions& o, Eigen::Vector3d* direction, double* turn_deg) {
  std::vector<cv::Point2f> pa, pb;
  Match(Detect(a, o), Detect(b, o), camera, o, &pa, &pb);
  int inliers = 0;
  Eigen::Vector3d turn_rad;
  if (!TravelFromMatches(pa, pb, camera, o, direction, &turn_rad, &inliers)) return false;
  *turn_deg = turn_rad.norm() * kRadToDeg;
  return true;
}

std::string MotionPanSummary::Report() const {
  return "pan from the motion " + FormatFixed(pan_deg, 2) + " +- " +
         FormatFixed(standard_error_deg, 2) + " deg over " + std::to_string(pairs.size()) +
         " pairs of frames; left out: " + std::to_string(left_out_turning) + " turning, " +
         std::to_string(left_out_radar) + " without the radar's velocity (standing, or too few " +
         "stationary detections), " + std::to_string(left_out_matches) + " with too few matches, " +
         std::to_string(left_out_gap) + " too far apart";
}

double PairMotion::PanDeg(const Eigen::Matrix3d& R_camera_radar) const {
  // On a turn the radar, ahead of the camera, moves faster sideways: omega x lever.
  const Eigen::Vector3d camera_velocity_mps =
      R_camera_radar * Eigen::Vector3d(radar_velocity_mps.x(), radar_velocity_mps.y(), 0) -
      (turn_rad / gap_s).cross(lever_m);
  return Wrap(PanOf(travel_direction) - PanOf(camera_velocity_mps));
}

const PairMotion* DriveMotion::NearFrame(std::size_t k) const {
  if (k < pairs.size() && pairs[k]) return &*pairs[k];
  if (k >= 1 && k - 1 < pairs.size() && pairs[k - 1]) return &*pairs[k - 1];
  return nullptr;
}

DriveMotion MeasureDriveMotion(const Dataset& d, const std::vector<FrameEntry>& frames,
                               const MotionPanOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  DriveMotion m;
  MotionPanSummary& s = m.left_out;
  Features next;
  bool have_next = false;
  bool range_rates = false;
  int scans_read = 0;
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) {
    m.pairs.emplace_back();
    const FrameEntry &e = frames[k], &f = frames[k + 1];
    const double gap_s = f.time_s - e.time_s;
    Features current = have_next ? std::move(next) : Features{};
    have_next = false;
    if (!(gap_s > 0 && gap_s <= o.max_gap_s)) {
      ++s.left_out_gap;
      continue;
    }
    const std::vector<RadarRecord> scan = d.ReadRadar(e);
    ++scans_read;
    for (const RadarRecord& r : scan) range_rates = range_rates || std::isfinite(r.vr_mps);
    PairMotion p;
    if (!RadarVelocity(scan, o, &p.radar_velocity_mps, &p.pair.stationary) ||
        p.radar_velocity_mps.norm() < o.min_speed_mps) {
      ++s.left_out_radar;
      continue;
    }
    const CameraModel camera = d.rig(e.rig_id).camera.Model();
    if (current.points.empty()) current = Detect(d.ReadImage(e), o);
    next = Detect(d.ReadImage(f), o);
    have_next = true;
    std::vector<cv::Point2f> pa, pb;
    Match(current, next, camera, o, &pa, &pb);
    if (!TravelFromMatches(pa, pb, camera, o, &p.travel_direction, &p.turn_rad, &p.pair.matches)) {
      ++s.left_out_matches;
      continue;
    }
    p.pair.turn_deg = p.turn_rad.norm() * kRadToDeg;
    if (p.pair.turn_deg > o.max_turn_deg || p.travel_direction.z() < 0.5) {
      ++s.left_out_turning;
      continue;
    }
    p.lever_m = d.rig(e.rig_id).T_camera_radar.topRightCorner<3, 1>();
    p.gap_s = gap_s;
    p.pair.frame = e.id;
    p.pair.speed_mps = p.radar_velocity_mps.norm();
    m.pairs.back() = p;
  }
  if (scans_read > 0 && !range_rates) {
    throw Error(frames.front().folder +
                ": no range rates (vr_mps) in the radar files: the pan from the motion needs them "
                "(re-import a recording made before radcam stored them)");
  }
  return m;
}

MotionPanSummary EstimateMotionPan(
    const Dataset& d, const std::vector<FrameEntry>& frames,
    const std::function<Eigen::Matrix3d(const FrameEntry&)>& R_camera_radar,
    const MotionPanOptions& o) {
  const DriveMotion m = MeasureDriveMotion(d, frames, o);
  MotionPanSummary s = m.left_out;
  for (std::size_t k = 0; k < m.pairs.size(); ++k) {
    if (!m.pairs[k]) continue;
    MotionPanPair p = m.pairs[k]->pair;
    p.pan_deg = m.pairs[k]->PanDeg(R_camera_radar(frames[k]));
    s.pairs.push_back(p);
  }
  if (s.pairs.empty()) {
    throw Error(frames.empty()
                    ? std::string("motion pan: no frames")
                    : frames.front().folder +
                          ": no pair of consecutive frames gives a direction of travel to both "
                          "sensors (" +
                          std::to_string(s.pairs_left_out()) + " pairs; " + s.Report() + ")");
  }
  std::vector<double> pans;
  for (const MotionPanPair& p : s.pairs) pans.push_back(p.pan_deg);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  s.pan_deg = median(pans);
  std::vector<double> deviations;
  for (double p : pans) deviations.push_back(std::abs(p - s.pan_deg));
  s.standard_error_deg = 1.2533 * 1.4826 * median(deviations) / std::sqrt(double(pans.size()));
  return s;
}

}  // namespace radcam::refine
