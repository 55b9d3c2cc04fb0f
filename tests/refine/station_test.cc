// The refinement on a station radcam generates (real SUMO, OSMesa and the radar model), one
// frame at a time, as `eval --refine` runs it.

#include <cmath>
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

// A cascade that learnt no roll leaves it anywhere in the paper's +-5 deg, and one frame's dozen
// detections pull roll only from near its minimum: started 4 deg of roll away (tilt and pan
// half a degree, what the cascade leaves), one search stops on the way; started again from rolls
// around the start, the search finds it on most frames.
TEST_F(RefineOnAStation, StartsAgainFromOtherRollsWhereOneFrameLeavesRollFarOff) {
  ScenarioFile file = ScenarioFile::Open("a9-gantry");
  for (const char* set :
       {"sampling.image_width_px=240", "sampling.image_height_px=150", "sampling.episodes=1",
        "sampling.frames_per_episode=30", "sampling.seed=41"}) {
    file.Set(set);
  }
  const std::string out = (dir_ / "station").string();
  synth::Generate(file, out, {});
  const Dataset d = Dataset::Open(out);
  std::vector<cv::Mat> images;
  for (const FrameEntry& e : d.frames()) images.push_back(d.ReadImage(e));
  const cv::Mat background = MedianBackground(images);
  const RigRecord& rig = d.rig(d.frames().front().rig_id);
  const CameraModel camera = rig.camera.Model();
  const Eigen::Isometry3d H = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");

  // The starts without the final polish, which hides part of what they do (it takes one start
  // alone to 0.29 deg here).
  RefineOptions unpolished;
  unpolished.polish_truncation_px = 0;
  RefineOptions single = unpolished;
  single.roll_starts = 1;
  double single_roll = 0, starts_roll = 0, unpolished_total = 0, polished_total = 0;
  int frames = 0, moved_start = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    std::vector<Eigen::Vector3d> points;
    for (const RadarRecord& r : d.ReadRadar(d.frames()[i])) points.push_back(r.position_m);
    int in_image = 0;
    for (const Eigen::Vector3d& p : points) in_image += ProjectPoint(camera, H, p).in_image;
    if (in_image < 10) continue;  // what eval keeps
    const LowerEdgeDistance edges(images[i], background, RefineOptions{});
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
      ScenarioFile file = ScenarioFile::Open("a9-gantry");
      for (const std::string& set :
           {std::string("sampling.image_width_px=240"), std::string("sampling.image_height_px=150"),
            std::string("sampling.episodes=1"), std::string("sampling.frames_per_episode=30"),
            std::string("sampling.seed=") + seed,
            std::string("station.camera.focal_length_mm=") + lens}) {
        file.Set(set);
      }
      const std::string out = (dir_ / (std::string("station-") + lens + "-" + seed)).string();
      synth::Generate(file, out, {});
      const Dataset d = Dataset::Open(out);
      std::vector<cv::Mat> images;
      for (const FrameEntry& e : d.frames()) images.push_back(d.ReadImage(e));
      const cv::Mat background = MedianBackground(images);
      const RigRecord& rig = d.rig(d.frames().front().rig_id);
      const CameraModel camera = rig.camera.Model();
      const Eigen::Isometry3d H = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
      double diagonal = 0, along_axes = 0;
      int frames = 0;
      for (std::size_t i = 0; i < images.size(); ++i) {
        std::vector<Eigen::Vector3d> points;
        for (const RadarRecord& r : d.ReadRadar(d.frames()[i])) points.push_back(r.position_m);
        int in_image = 0;
        for (const Eigen::Vector3d& p : points) in_image += ProjectPoint(camera, H, p).in_image;
        if (in_image < 10) continue;
        const LowerEdgeDistance edges(images[i], background, RefineOptions{});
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
