// What the geometric refinement (refine/) does with no model. Per station the median
// background, then
// - per frame (the random protocol's view): each frame refined alone from the true extrinsic
//   and from it decalibrated by U(+-spread) of tilt and pan and U(+-roll_spread) of roll;
// - `station` (calibrate's view): 400 frames spread over the station refined at once, from
//   `decalibrations` decalibrations drawn from the paper's range (U(+-10) tilt and pan, U(+-5)
//   roll).
// Prints the mean absolute error and bias per axis.
//
//   radcam_bench_refine DATASET [frames=400] [spread_deg=1] [roll_spread_deg=5]
//                       [foreground_threshold] [truncation_px]
//   radcam_bench_refine DATASET station [decalibrations=10]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/rigid.h"
#include "radcam/core/rotation.h"
#include "radcam/refine/refine.h"

using namespace radcam;

namespace {

struct Tally {
  double abs[3] = {}, sum[3] = {};
  long n = 0;
  void Add(const TiltPanRoll& e) {
    const double v[3] = {e.tilt_deg, e.pan_deg, e.roll_deg};
    for (int i = 0; i < 3; ++i) abs[i] += std::abs(v[i]), sum[i] += v[i];
    ++n;
  }
  void Print(const char* what) const {
    const double k = std::max(1L, n);
    std::printf("%-15s mean abs tilt %.3f pan %.3f roll %.3f deg, bias %+.3f %+.3f %+.3f (%ld)\n",
                what, abs[0] / k, abs[1] / k, abs[2] / k, sum[0] / k, sum[1] / k, sum[2] / k, n);
  }
};

TiltPanRoll ErrorOf(const Eigen::Isometry3d& H, const Eigen::Isometry3d& truth) {
  return TiltPanRollFromRotation(H.linear() * truth.linear().transpose());
}

cv::Mat BackgroundOf(const Dataset& d, const std::vector<const FrameEntry*>& frames,
                     const refine::RefineOptions& o) {
  std::vector<cv::Mat> images;
  const std::size_t n = std::min<std::size_t>(o.background_frames, frames.size());
  for (std::size_t k = 0; k < n; ++k) images.push_back(d.ReadImage(*frames[k * frames.size() / n]));
  return refine::MedianBackground(images);
}

int Station(const Dataset& d, const std::map<int, std::vector<const FrameEntry*>>& by_rig,
            int decalibrations) {
  const refine::RefineOptions o;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Tally start, refined;
  for (const auto& [id, rig_frames] : by_rig) {
    const RigRecord& rig = d.rig(id);
    const Eigen::Isometry3d H = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
    const cv::Mat background = BackgroundOf(d, rig_frames, o);
    std::vector<refine::LowerEdgeDistance> edges;
    std::vector<std::vector<Eigen::Vector3d>> points;
    const std::size_t n = std::min<std::size_t>(400, rig_frames.size());
    edges.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      const FrameEntry& f = *rig_frames[k * rig_frames.size() / n];
      edges.emplace_back(d.ReadImage(f), background, o);
      points.emplace_back();
      for (const RadarRecord& r : d.ReadRadar(f)) points.back().push_back(r.position_m);
    }
    std::vector<refine::RefineFrame> frames;
    for (std::size_t k = 0; k < n; ++k) frames.push_back({&edges[k], &points[k]});
    for (int k = 0; k < decalibrations; ++k) {
      Decalibration dec;
      dec.angles = {10 * u(rng), 10 * u(rng), 5 * u(rng)};
      const Eigen::Isometry3d H0 = Decalibrate(dec, H);
      refine::RefineSummary summary;
      const Eigen::Isometry3d R =
          refine::RefineRotation(rig.camera.Model(), H0, frames, o, &summary);
      const TiltPanRoll e = ErrorOf(R, H);
      std::printf(
          "rig %d, decalibration %+.2f %+.2f %+.2f: refined %+.3f %+.3f %+.3f deg, "
          "%.2f -> %.2f px RMS, %d evaluations\n",
          id, dec.angles.tilt_deg, dec.angles.pan_deg, dec.angles.roll_deg, e.tilt_deg, e.pan_deg,
          e.roll_deg, summary.initial_rms_px, summary.final_rms_px, summary.evaluations);
      start.Add(ErrorOf(H0, H));
      refined.Add(e);
    }
  }
  start.Print("start");
  refined.Print("refined");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s DATASET [frames] [spread_deg] [roll_spread_deg] "
                 "[foreground_threshold] [truncation_px]\n",
                 argv[0]);
    return 2;
  }
  const Dataset d = Dataset::Open(argv[1]);
  std::map<int, std::vector<const FrameEntry*>> by_rig;
  for (const FrameEntry& f : d.frames()) by_rig[f.rig_id].push_back(&f);
  if (argc > 2 && std::string(argv[2]) == "station")
    return Station(d, by_rig, argc > 3 ? std::atoi(argv[3]) : 10);
  const int frames = argc > 2 ? std::atoi(argv[2]) : 400;
  const double spread = argc > 3 ? std::atof(argv[3]) : 1.0;
  const double roll_spread = argc > 4 ? std::atof(argv[4]) : 5.0;
  refine::RefineOptions o;
  if (argc > 5) o.foreground_threshold = std::atoi(argv[5]);
  if (argc > 6) o.truncation_px = std::atof(argv[6]);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Tally start, from_truth, from_start;
  for (const auto& [id, rig_frames] : by_rig) {
    const RigRecord& rig = d.rig(id);
    const CameraModel camera = rig.camera.Model();
    const Eigen::Isometry3d H = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
    const cv::Mat background = BackgroundOf(d, rig_frames, o);
    const int per_rig = std::max<int>(1, frames / by_rig.size());
    for (int k = 0; k < per_rig && k < static_cast<int>(rig_frames.size()); ++k) {
      const FrameEntry& f = *rig_frames[k * rig_frames.size() / per_rig];
      std::vector<Eigen::Vector3d> points;
      for (const RadarRecord& r : d.ReadRadar(f)) points.push_back(r.position_m);
      const refine::LowerEdgeDistance edges(d.ReadImage(f), background, o);
      const std::vector<refine::RefineFrame> one = {{&edges, &points}};
      Decalibration dec;
      dec.angles = {spread * u(rng), spread * u(rng), roll_spread * u(rng)};
      const Eigen::Isometry3d H0 = Decalibrate(dec, H);
      start.Add(ErrorOf(H0, H));
      from_truth.Add(ErrorOf(refine::RefineRotation(camera, H, one, o), H));
      from_start.Add(ErrorOf(refine::RefineRotation(camera, H0, one, o), H));
    }
  }
  std::printf("%s, %zu stations, foreground threshold %d, truncation %.1f px\n", argv[1],
              by_rig.size(), o.foreground_threshold, o.truncation_px);
  start.Print("start");
  from_start.Print("refined");
  from_truth.Print("from the truth");
}
