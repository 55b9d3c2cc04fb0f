#include "radcam/refine/refine.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/flat_radar.h"
#include "radcam/core/projection.h"
#include "radcam/core/validator.h"

namespace radcam::refine {

bool RefineOptions::IsValid(std::string* why) const {
  const Validator v("refine.");
  Validate(v);
  return v.Report(why);
}

void RefineOptions::Validate(const Validator& v) const {
  if (background_frames < 3) {
    return v.Fail("background_frames",
                  " must be >= 3 (a median), got " + std::to_string(background_frames));
  }
  if (foreground_threshold < 1 || foreground_threshold > 255) {
    return v.Fail("foreground_threshold",
                  " must be in [1, 255] grey levels, got " + std::to_string(foreground_threshold));
  }
  if (close_px < 1 || close_px > 15 || close_px % 2 == 0) {
    return v.Fail("close_px", " must be odd, in [1, 15] pixels, got " + std::to_string(close_px));
  }
  v.NonNegative("road_offset_m", road_offset_m, "metres");
  v.InRange("max_road_offset_m", max_road_offset_m, 0, 10, "metres");
  if (estimate_road_offset && road_offset_m > max_road_offset_m) {
    return v.Fail("road_offset_m",
                  " must be <= max_road_offset_m (" + std::to_string(max_road_offset_m) +
                      " metres) to be estimated, got " + std::to_string(road_offset_m));
  }
  v.Positive("first_offset_step_m", first_offset_step_m, "metres");
  v.Positive("truncation_px", truncation_px, "pixels");
  if (wide_steps < 0)
    return v.Fail("wide_steps", " must be >= 0, got " + std::to_string(wide_steps));
  v.InRange("wide_truncation_factor", wide_truncation_factor, 1, 100, "");
  v.Positive("last_step_deg", last_step_deg, "degrees");
  v.InRange("first_step_deg", first_step_deg, last_step_deg, 10, "degrees");
  if (roll_starts < 1 || roll_starts > 41 || roll_starts % 2 == 0) {
    return v.Fail("roll_starts", " must be odd, in [1, 41] (centred on the start), got " +
                                     std::to_string(roll_starts));
  }
  v.InRange("roll_start_spacing_deg", roll_start_spacing_deg, 0.1, 10, "degrees");
  v.NonNegative("polish_truncation_px", polish_truncation_px, "pixels");
  if (polish_truncation_px > 0) {
    v.InRange("polish_first_step_deg", polish_first_step_deg, last_step_deg, first_step_deg,
              "degrees");
  }
  v.InRange("max_foreground_share", max_foreground_share, 0, 1, "");
}

cv::Mat MedianBackground(const std::vector<cv::Mat>& images) {
  if (images.empty()) throw Error("a station's background needs at least one image, got none");
  for (const cv::Mat& m : images) {
    if (m.size() != images.front().size() || m.type() != CV_8UC3) {
      throw Error("a station's background needs 8-bit BGR images of one size; got " +
                  std::to_string(m.cols) + "x" + std::to_string(m.rows) + " beside " +
                  std::to_string(images.front().cols) + "x" + std::to_string(images.front().rows));
    }
  }
  const int n = static_cast<int>(images.size());
  cv::Mat background(images.front().size(), CV_8UC3);
  std::vector<unsigned char> values(n);
  for (int y = 0; y < background.rows; ++y) {
    for (int x = 0; x < background.cols; ++x) {
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < n; ++k) values[k] = images[k].at<cv::Vec3b>(y, x)[c];
        std::nth_element(values.begin(), values.begin() + n / 2, values.end());
        background.at<cv::Vec3b>(y, x)[c] = values[n / 2];
      }
    }
  }
  return background;
}

LowerEdgeDistance::LowerEdgeDistance(const cv::Mat& image, const cv::Mat& background,
                                     const RefineOptions& options) {
  if (image.size() != background.size() || image.type() != background.type()) {
    throw Error("a frame of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " against a background of " + std::to_string(background.cols) + "x" +
                std::to_string(background.rows));
  }
  cv::Mat diff;
  cv::absdiff(image, background, diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat largest = channels[0];
  for (std::size_t c = 1; c < channels.size(); ++c) largest = cv::max(largest, channels[c]);
  foreground_ = largest >= options.foreground_threshold;
  if (options.close_px > 1) {
    cv::morphologyEx(
        foreground_, foreground_, cv::MORPH_CLOSE,
        cv::getStructuringElement(cv::MORPH_RECT, cv::Size(options.close_px, options.close_px)));
  }
  // 0 on the lower edges (what distanceTransform measures to), 255 elsewhere.
  cv::Mat not_edge(image.size(), CV_8U, cv::Scalar(255));
  for (int y = 0; y < image.rows; ++y) {
    const unsigned char* here = foreground_.ptr<unsigned char>(y);
    const unsigned char* below =
        y + 1 < image.rows ? foreground_.ptr<unsigned char>(y + 1) : nullptr;
    unsigned char* out = not_edge.ptr<unsigned char>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (here[x] && !(below && below[x])) out[x] = 0;
    }
  }
  cv::distanceTransform(not_edge, distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
}

double LowerEdgeDistance::foreground_share() const {
  return foreground_.empty()
             ? 0.0
             : cv::countNonZero(foreground_) / static_cast<double>(foreground_.total());
}

void CheckFixedCamera(const std::vector<const LowerEdgeDistance*>& frames,
                      const RefineOptions& options, const std::string& what) {
  if (frames.empty()) return;
  double share = 0;
  for (const LowerEdgeDistance* f : frames) share += f->foreground_share() / frames.size();
  if (share > options.max_foreground_share) {
    throw Error(what + ": its frames differ from their median background in " +
                std::to_string(static_cast<int>(std::lround(100 * share))) +
                " % of the pixels on average (refine.max_foreground_share: " +
                std::to_string(static_cast<int>(std::lround(100 * options.max_foreground_share))) +
                " %); the refinement needs a fixed camera over moving traffic");
  }
}

double LowerEdgeDistance::At(double u, double v) const {
  const int x = std::clamp(static_cast<int>(std::floor(u)), 0, distance_.cols - 2);
  const int y = std::clamp(static_cast<int>(std::floor(v)), 0, distance_.rows - 2);
  const double fx = std::clamp(u - x, 0.0, 1.0), fy = std::clamp(v - y, 0.0, 1.0);
  auto d = [&](int yy, int xx) { return static_cast<double>(distance_.at<float>(yy, xx)); };
  return (1 - fy) * ((1 - fx) * d(y, x) + fx * d(y, x + 1)) +
         fy * ((1 - fx) * d(y + 1, x) + fx * d(y + 1, x + 1));
}

namespace {

// Where the search is: the turn on the camera side, and how far the detections are lowered.
struct State {
  TiltPanRoll angles;
  double offset_m = 0;
};

// One frame of the problem. `planar`: a 2D radar's z = 0 detections, with the radar's pose over
// the road to put them back on a plane.
struct ProblemFrame {
  const LowerEdgeDistance* edges = nullptr;
  std::vector<Eigen::Vector3d> points;
  bool planar = false;
  Eigen::Isometry3d T_world_radar = Eigen::Isometry3d::Identity();
};

// The road point under a 2D detection (x, y, 0): the point at its slant range and azimuth that
// lies height_m above the road, lowered onto the road along the world's up.
Eigen::Vector3d RoadPointOfPlanar(const Eigen::Vector3d& p, const ProblemFrame& f,
                                  double height_m) {
  return OnPlane(p, f.T_world_radar, height_m) -
         height_m * f.T_world_radar.linear().transpose() * Eigen::Vector3d::UnitZ();
}

// The moves along two and then three of the angles at once (tilt, pan, roll signs), in the
// order the search tries them.
std::vector<Eigen::Vector3d> Diagonals() {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 3; ++k) {
    for (int l = k + 1; l < 3; ++l) {
      for (double sk : {-1.0, 1.0}) {
        for (double sl : {-1.0, 1.0}) {
          Eigen::Vector3d d = Eigen::Vector3d::Zero();
          d[k] = sk;
          d[l] = sl;
          out.push_back(d);
        }
      }
    }
  }
  for (double s0 : {-1.0, 1.0}) {
    for (double s1 : {-1.0, 1.0}) {
      for (double s2 : {-1.0, 1.0}) out.emplace_back(s0, s1, s2);
    }
  }
  return out;
}

struct Problem {
  const CameraModel& camera;
  const Eigen::Isometry3d& H;
  std::vector<ProblemFrame> frames;
  long detections = 0;
  int evaluations = 0;

  Eigen::Isometry3d At(const TiltPanRoll& angles) const {
    Decalibration turn;
    turn.angles = angles;
    return Decalibrate(turn, H);
  }
  // Summed squared truncated distances of the detections lowered by the state's offset, pixels
  // squared.
  double Cost(const State& x, double truncation_px) { return Cost(x, At(x.angles), truncation_px); }
  // The same with the state's extrinsic T = At(x.angles) already at hand.
  double Cost(const State& x, const Eigen::Isometry3d& T, double truncation_px) {
    ++evaluations;
    const Eigen::Vector3d down(0, 0, x.offset_m);
    double cost = 0;
    for (const ProblemFrame& f : frames) {
      const LowerEdgeDistance* edges = f.edges;
      for (const Eigen::Vector3d& p : f.points) {
        const Projection pr =
            ProjectPoint(camera, T, f.planar ? RoadPointOfPlanar(p, f, x.offset_m) : p - down);
        const double d =
            pr.in_image ? std::min(edges->At(pr.uv.x(), pr.uv.y()), truncation_px) : truncation_px;
        cost += d * d;
      }
    }
    return cost;
  }
};

}  // namespace

Eigen::Isometry3d RefineRotation(const CameraModel& camera, const Eigen::Isometry3d& H,
                                 const std::vector<RefineFrame>& frames,
                                 const RefineOptions& options, RefineSummary* summary,
                                 const Admissible& admissible) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  Problem problem{camera, H, {}, 0, 0};
  for (const RefineFrame& f : frames) {
    problem.detections += static_cast<long>(f.points_radar->size());
    ProblemFrame pf;
    pf.edges = f.edges;
    pf.points = *f.points_radar;
    pf.planar = f.T_world_radar && AllFlat(pf.points);
    if (f.T_world_radar) pf.T_world_radar = *f.T_world_radar;
    problem.frames.push_back(std::move(pf));
  }
  State x;
  x.offset_m = options.road_offset_m;
  double TiltPanRoll::*const axes[] = {&TiltPanRoll::tilt_deg, &TiltPanRoll::pan_deg,
                                       &TiltPanRoll::roll_deg};
  const double initial = problem.Cost(x, options.truncation_px);
  const bool bounded = admissible && admissible(problem.At(x.angles));
  auto allowed = [&](const Eigen::Isometry3d& T) { return !bounded || admissible(T); };
  // One move of the search along axis k (0-2: tilt, pan, roll; 3: the offset) by `sign` steps.
  auto moved = [&](State y, int k, double sign, double step_deg) {
    if (k < 3) {
      y.angles.*axes[k] += sign * step_deg * (k == 2 ? 2 : 1);  // roll's steps are twice as long
    } else {
      y.offset_m = std::clamp(
          y.offset_m + sign * step_deg / options.first_step_deg * options.first_offset_step_m, 0.0,
          options.max_road_offset_m);
    }
    return y;
  };
  const int dimensions = options.estimate_road_offset ? 4 : 3;
  const std::vector<Eigen::Vector3d> diagonals =
      options.diagonal_moves ? Diagonals() : std::vector<Eigen::Vector3d>();
  // Halving steps from `first_step_deg` down to last_step_deg from `x`; at each, move along any
  // axis while that lowers the cost truncated at truncation_at(the step's level), and where no
  // axis does, along the first diagonal that does.
  auto search = [&](State x, double first_step_deg, auto truncation_at) {
    int level = 0;
    for (double step = first_step_deg; step >= options.last_step_deg * (1 - 1e-9);
         step /= 2, ++level) {
      const double truncation = truncation_at(level);
      double best = problem.Cost(x, truncation);
      auto tried = [&](const State& y) {
        const Eigen::Isometry3d T = problem.At(y.angles);
        if (!allowed(T)) return false;
        const double c = problem.Cost(y, T, truncation);
        if (!(c < best - 1e-9)) return false;
        best = c;
        x = y;
        return true;
      };
      for (bool improved = true; improved;) {
        improved = false;
        for (int k = 0; k < dimensions; ++k) {
          for (double sign : {-1.0, 1.0}) improved = tried(moved(x, k, sign, step)) || improved;
        }
        for (std::size_t d = 0; d < diagonals.size() && !improved; ++d) {
          State y = x;
          for (int k = 0; k < 3; ++k) {
            if (diagonals[d][k] != 0) y = moved(y, k, diagonals[d][k], step);
          }
          improved = tried(y);
        }
      }
    }
    return x;
  };
  auto usual = [&](int level) {
    return options.truncation_px *
           (level < options.wide_steps ? options.wide_truncation_factor : 1.0);
  };
  auto polish = [&](int) { return options.polish_truncation_px; };
  const int half = options.roll_starts / 2;
  State best_x = search(x, options.first_step_deg, usual);
  double best_cost = problem.Cost(best_x, options.truncation_px);
  int best_start = 0;
  for (int r = -half; r <= half; ++r) {
    if (r == 0) continue;
    State y = x;
    y.angles.roll_deg += r * options.roll_start_spacing_deg;
    if (!allowed(problem.At(y.angles))) continue;
    y = search(y, options.first_step_deg, usual);
    const double c = problem.Cost(y, options.truncation_px);
    if (c < best_cost - 1e-9) {
      best_cost = c;
      best_x = y;
      best_start = r;
    }
  }
  if (options.polish_truncation_px > 0) {
    best_x = search(best_x, options.polish_first_step_deg, polish);
    best_cost = problem.Cost(best_x, options.truncation_px);
  }
  x = best_x;
  if (summary) {
    const double n = std::max(1L, problem.detections);
    summary->correction = x.angles;
    summary->road_offset_m = x.offset_m;
    summary->initial_rms_px = std::sqrt(initial / n);
    summary->final_rms_px = std::sqrt(best_cost / n);
    summary->detections = problem.detections;
    summary->evaluations = problem.evaluations;
    summary->roll_start = best_start;
  }
  return problem.At(x.angles);
}

}  // namespace radcam::refine
