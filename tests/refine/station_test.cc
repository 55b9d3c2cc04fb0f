// The refinement on a station radcam generates (real SUMO, OSMesa and the radar model), one
// frame at a time, as `eval --refine` runs it.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/projection.h"
#include "radcam/core/rigid.h"
#include "radcam/core/rotation.h"
#include "radcam/refine/refine.h"
#include "radcam/scenarios/scenario.h"
#include "radcam/synth/generate.h"

namespace radcam::refine {
namespace {

using RefineOnAStation = test::TempDirTest;

// An a9-gantry station generated at 240x150 (30 frames; `lens`: its focal length in mm, "" the
// scenario's): every frame's image and detections, their median background, the camera and the
// true extrinsic.
struct GeneratedStation {
  std::vector<cv::Mat> images;
  std::vector<std::vector<Eigen::Vector3d>> points;
  cv::Mat background;
  CameraModel camera;
  Eigen::Isometry3d H;

  // What eval keeps: at least 10 of frame i's detections in the image through the truth.
  bool Kept(std::size_t i) const {
    int in_image = 0;
    for (const Eigen::Vector3d& p : points[i]) in_image += ProjectPoint(camera, H, p).in_image;
    return in_image >= 10;
  }
};
GeneratedStation Generate(const std::filesystem::path& out, const std::string& seed,
                          const std::string& lens = "") {
  ScenarioFile file = ScenarioFile::Open("a9-gantry");
  for (const char* set : {"sampling.image_width_px=240", "sampling.image_height_px=150",
                          "sampling.episodes=1", "sampling.frames_per_episode=30"}) {
    file.Set(set);
  }
  file.Set("sampling.seed=" + seed);
  if (!lens.empty()) file.Set("station.camera.focal_length_mm=" + lens);
  synth::Generate(file, out.string(), {});
  const Dataset d = Dataset::Open(out.string());
  GeneratedStation st;
  for (const FrameEntry& e : d.frames()) {
    st.images.push_back(d.ReadImage(e));
    st.points.emplace_back();
    for (const RadarRecord& r : d.ReadRadar(e)) st.points.back().push_back(r.position_m);
  }
  st.background = MedianBackground(st.images);
  const RigRecord& rig = d.rig(d.frames().front().rig_id);
  st.camera = rig.camera.Model();
  st.H = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
  return st;
}

// A cascade that learnt no roll leaves it anywhere in the paper's +-5 deg, and one frame's dozen
// detections pull roll only from near its minimum: started 4 deg of roll away (tilt and pan
// half a degree, what the cascade leaves), one search stops on the way; started again from rolls
// around the start, the search finds it on most frames.
TEST_F(RefineOnAStation, StartsAgainFromOtherRollsWhereOneFrameLeavesRollFarOff) {
  const GeneratedStation st = Generate(dir_ / "station", "41");
  const std::vector<cv::Mat>& images = st.images;
  const CameraModel& camera = st.camera;
  const Eigen::Isometry3d& H = st.H;

  // The starts without the final polish, which hides part of what they do (it takes one start
  // alone to 0.29 deg here).
  RefineOptions unpolished;
  unpolished.polish_truncation_px = 0;
  RefineOptions single = unpolished;
  single.roll_starts = 1;
  double single_roll = 0, starts_roll = 0, unpolished_total = 0, polished_total = 0;
  int frames = 0, moved_start = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!st.Kept(i)) continue;
    const std::vector<Eigen::Vector3d>& points = st.points[i];
    const LowerEdgeDistance edges(images[i], st.background, RefineOptions{});
    Decalibration dec;
    dec.angles = {0.5, -0.5, i % 2 ? 4.0 : -4.0};
    const Eigen::Isometry3d start = Decalibrate(dec, H);
    const std::vector<RefineFrame> one = {{&edges, &points}};
    RefineSummary summary;
    const Eigen::Isometry3d a = RefineRotation(camera, start, one, single);
    const Eigen::Isometry3d b = RefineRotation(camera, start, one, unpolished, &summary);
    const Eigen::Isometry3d c = RefineRotation(camera, start, one, RefineOptions{});
    single_roll += RotationErrorDeg(a.linear(), H.linear()).roll_deg;
    starts_roll += RotationErrorDeg(b.linear(), H.linear()).roll_deg;
    unpolished_total += RotationErrorDeg(b.linear(), H.linear()).total_deg;
    polished_total += RotationErrorDeg(c.linear(), H.linear()).total_deg;
    moved_start += summary.roll_start != 0;
    ++frames;
  }
  ASSERT_GE(frames, 20);
  single_roll /= frames;
  starts_roll /= frames;
  // When written (masks as thresholded, before refine.close_px) one start left 1.03 deg and the
  // starts 0.44; with the vehicles' masks closed one start leaves 0.54 and the starts 0.32.
  EXPECT_GT(single_roll, 0.45);
  EXPECT_LT(starts_roll, 0.7 * single_roll);
  EXPECT_LT(starts_roll, 0.45);
  EXPECT_GE(moved_start, frames / 6);
  // The polish (a last search truncated at 2 px) on top: 0.39 -> 0.32 deg when written.
  EXPECT_LT(polished_total, 0.9 * unpolished_total);
  std::printf("mean roll error over %d frames from 4 deg: one start %.2f, %d starts %.2f deg\n",
              frames, single_roll, RefineOptions{}.roll_starts, starts_roll);
  std::printf("mean total error: unpolished %.3f, polished %.3f deg\n", unpolished_total / frames,
              polished_total / frames);
}

// Under real lower edges one frame's fit trades pan against roll (and tilt) along valleys where a
// move along one axis goes up and a move along two goes down. Four stations (16 and 35 mm lenses,
// two seeds, 30 frames each), every frame refined alone from tilt 0.5, pan -0.5, roll +-4 deg:
// the search with the diagonal moves ends nearer the truth over them (when written: 1.40 against
// 1.52 deg summed over the four stations' means; not on every station, 0.45 against 0.43 on one).
TEST_F(RefineOnAStation, DiagonalMovesEndNearerTheTruthPerFrame) {
  RefineOptions axes;
  axes.diagonal_moves = false;
  double diagonal_sum = 0, axes_sum = 0;
  for (const char* lens : {"16", "35"}) {
    for (const char* seed : {"41", "42"}) {
      const GeneratedStation st =
          Generate(dir_ / (std::string("station-") + lens + "-" + seed), seed, lens);
      double diagonal = 0, along_axes = 0;
      int frames = 0;
      const CameraModel& camera = st.camera;
      const Eigen::Isometry3d& H = st.H;
      for (std::size_t i = 0; i < st.images.size(); ++i) {
        if (!st.Kept(i)) continue;
        const std::vector<Eigen::Vector3d>& points = st.points[i];
        const LowerEdgeDistance edges(st.images[i], st.background, RefineOptions{});
        Decalibration dec;
        dec.angles = {0.5, -0.5, i % 2 ? 4.0 : -4.0};
        const Eigen::Isometry3d start = Decalibrate(dec, H);
        const std::vector<RefineFrame> one = {{&edges, &points}};
        diagonal += RotationErrorDeg(RefineRotation(camera, start, one, RefineOptions{}).linear(),
                                     H.linear())
                        .total_deg;
        along_axes +=
            RotationErrorDeg(RefineRotation(camera, start, one, axes).linear(), H.linear())
                .total_deg;
        ++frames;
      }
      ASSERT_GE(frames, 10) << lens << " mm, seed " << seed;
      std::printf(
          "%s mm, seed %s, %d frames: mean total error %.3f with the diagonal moves, "
          "%.3f along one axis at a time\n",
          lens, seed, frames, diagonal / frames, along_axes / frames);
      diagonal_sum += diagonal / frames;
      axes_sum += along_axes / frames;
    }
  }
  EXPECT_LT(diagonal_sum, 0.95 * axes_sum);
}

}  // namespace
}  // namespace radcam::refine
