// The generation pipeline's pure parts, in milliseconds: no SUMO, no GL.

#include <set>

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "radcam/core/error.h"
#include "radcam/synth/episode.h"
#include "radcam/synth/generate.h"

namespace radcam::synth {
namespace {

GTEST_TEST(Synth, FrameIdsSortAsGenerated) {
  EXPECT_EQ(FrameId(3, 42), "e0003-000042");
  EXPECT_LT(FrameId(0, 999999), FrameId(1, 0));
  EXPECT_LT(FrameId(2, 9), FrameId(2, 10));
}

// Every frame of every episode in exactly one shard, whatever the shard count, and episodes cut
// into windows when there are more shards than episodes.
GTEST_TEST(Synth, ShardsAreDisjointAndTogetherTheWhole) {
  for (const auto& [episodes, frames] : {std::pair{1, 100}, std::pair{3, 7}, std::pair{20, 50}}) {
    for (int count : {1, 2, 3, 8, 64}) {
      std::set<std::pair<int, int>> seen;
      long n = 0;
      for (int index = 0; index < count; ++index) {
        for (const WorkItem& it : PlanShard(episodes, frames, {index, count})) {
          ASSERT_GT(it.frames, 0);
          for (int f = it.first_frame; f < it.first_frame + it.frames; ++f) {
            EXPECT_TRUE(seen.insert({it.episode, f}).second) << it.episode << " " << f;
            ++n;
          }
        }
      }
      EXPECT_EQ(n, static_cast<long>(episodes) * frames)
          << episodes << "x" << frames << "/" << count;
    }
  }
  // One 100-frame episode over 4 shards: one window of 25 frames each.
  const std::vector<WorkItem> second = PlanShard(1, 100, {1, 4});
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].first_frame, 25);
  EXPECT_EQ(second[0].frames, 25);
}

GTEST_TEST(Synth, DetectionsAndTruthBecomeDatasetRecords) {
  radar::Detection d;
  d.position_m = {80.5, -3.25, -8.5};
  d.velocity_mps = {-30, 0.5};
  d.radial_velocity_mps = -29.9;
  d.rcs_dbsm = 11.5;
  d.vehicle_id = 7;
  radar::Detection clutter;
  clutter.vehicle_id = 0;
  std::vector<std::uint32_t> of;
  const std::vector<RadarRecord> r = ToRadarRecords({d, clutter}, &of);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].position_m, d.position_m);
  EXPECT_EQ(r[0].vx_mps, -30);
  EXPECT_EQ(r[0].vy_mps, 0.5);
  EXPECT_EQ(r[0].vr_mps, -29.9);
  EXPECT_EQ(r[0].rcs_dbsm, 11.5);
  EXPECT_EQ(of, (std::vector<std::uint32_t>{7, 0}));

  WorldState world;
  Vehicle seen, hidden;
  seen.id = 7;
  seen.vehicle_class = VehicleClass::kTruck;
  seen.length_m = 9.5;
  hidden.id = 8;
  world.vehicles = {seen, hidden};
  render::VehicleVisibility vis_seen, vis_hidden;
  vis_seen.visible_pixels = 30;
  vis_seen.visible_fraction = 0.75;
  vis_seen.box = cv::Rect(10, 20, 6, 5);
  const std::vector<TruthVehicle> t = ToTruth(world, {vis_seen, vis_hidden});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].id, 7u);
  EXPECT_EQ(t[0].vehicle_class, VehicleClass::kTruck);
  EXPECT_EQ(t[0].length_m, 9.5);
  EXPECT_EQ(t[0].box_u0, 10);
  EXPECT_EQ(t[0].box_v1, 25);  // exclusive
  EXPECT_EQ(t[0].visible_fraction, 0.75);
  EXPECT_EQ(t[1].box_u0, -1);  // not visible
}

GTEST_TEST(Synth, RenderOptionsFollowTheScenario) {
  ScenarioFile file = ScenarioFile::FromString(
      "name: x\nenvironment: {weather: fog, fog_visibility_m: 300, exposure_ev: 0.5, "
      "time_of_day_h: 9}\nsampling: {seed: 4, supersampling: 2, multisampling: 4}\n",
      "x.yaml");
  const Scenario s = file.Episode(0);
  const render::RenderOptions o = RenderOptionsFor(s);
  EXPECT_EQ(o.fog_visibility_m, 300);
  EXPECT_EQ(o.effects.exposure_ev, 0.5);
  EXPECT_EQ(o.time_of_day_h, 9);
  EXPECT_EQ(o.supersampling, 2);
  // Not beyond the camera's 1920 pixels: at 960 wide at most 2, at 1920 none.
  ScenarioFile big = file;
  big.Set("sampling.supersampling=4");
  big.Set("sampling.image_width_px=960");
  big.Set("sampling.image_height_px=600");
  EXPECT_EQ(RenderOptionsFor(big.Episode(0)).supersampling, 2);
  big.Set("sampling.image_width_px=1920");
  big.Set("sampling.image_height_px=1200");
  EXPECT_EQ(RenderOptionsFor(big.Episode(0)).supersampling, 1);
  EXPECT_EQ(o.samples, 4);
  EXPECT_TRUE(o.ground_per_pixel);  // generator version 4's images unless the scenario says
  ScenarioFile every_sample = file;
  every_sample.Set("sampling.ground_per_pixel=false");
  EXPECT_FALSE(RenderOptionsFor(every_sample.Episode(0)).ground_per_pixel);
  EXPECT_EQ(o.road_wetness, 0);  // dry unless the scenario says
  ScenarioFile wet = file;
  wet.Set("environment.weather=rain");
  wet.Set("environment.road_wetness=1");
  EXPECT_EQ(RenderOptionsFor(wet.Episode(0)).road_wetness, 1);
  wet.Set("environment.road_wetness=2");
  try {
    wet.Episode(0);
    ADD_FAILURE() << "a road wetness of 2 was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("environment.road_wetness"), std::string::npos)
        << e.what();
  }
  // The scenery is the episode's own: another episode, other trees.
  Scenario other = s;
  other.episode = 1;
  EXPECT_NE(RenderOptionsFor(other).scenery_seed, o.scenery_seed);
  const RigRecord rig = RigFor(s);
  EXPECT_EQ(rig.camera.width_px, s.sampling.image_width_px);
  EXPECT_TRUE(test::MatricesNear(rig.T_camera_radar, s.T_camera_radar().matrix(), 1e-15));
}

}  // namespace
}  // namespace radcam::synth
