// Sensors on a SUMO vehicle (ego rigs, docs/scenario.md): the built-in ego-nuscenes rig run
// through the real pipeline (SUMO, OSMesa, the radar model) on a few small frames, checked
// against transforms built here by hand from the ego's SUMO pose and the scenario's numbers.

#include <cmath>
#include <deque>
#include <future>

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "radcam/core/projection.h"
#include "radcam/core/random.h"
#include "radcam/core/roadside.h"
#include "radcam/scenarios/scenario.h"
#include "radcam/sim/traffic_simulation.h"
#include "radcam/synth/episode.h"

namespace radcam::synth {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kFrames = 6;

Scenario SmallEgoRig() {
  ScenarioFile file = ScenarioFile::Open("ego-nuscenes");
  for (const char* set :
       {"sampling.image_width_px=160", "sampling.image_height_px=90", "sampling.supersampling=1",
        "ego.camera_delay_s=-0.05", "ego.desired_speed_kmh=40", "sampling.frame_interval_s=0.5"}) {
    file.Set(set);
  }
  return file.Episode(0);
}

// A rigid transform from a rotation and a translation, written out.
Eigen::Matrix4d Rigid(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

// The ego's body frame from SUMO's report of it moved on by dt: the rear axle rear_axle_m ahead
// of the rear bumper, i.e. (length / 2 - rear_axle_m) behind the footprint's centre.
Eigen::Matrix4d BodyInWorld(const Vehicle& ego, double rear_axle_m, double dt_s) {
  const double c = std::cos(ego.heading_deg * kDeg), s = std::sin(ego.heading_deg * kDeg);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  const double back = ego.length_m / 2 - rear_axle_m - ego.speed_mps * dt_s;
  return Rigid(R, Eigen::Vector3d(ego.centre_m.x() - back * c, ego.centre_m.y() - back * s,
                                  ego.centre_m.z()));
}

// A camera looking along the body's x turned by yaw (left) and pitch (down), roll about its
// optical axis, built from its axes: z forward, x right, y down.
Eigen::Matrix4d CameraInBody(const MountPose& m) {
  const double y = m.yaw_deg * kDeg, p = m.pitch_deg * kDeg;
  const Eigen::Vector3d forward(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), -std::sin(p));
  const Eigen::Vector3d right0(std::sin(y), -std::cos(y), 0);
  const Eigen::Vector3d down0 = forward.cross(right0);
  const double r = m.roll_deg * kDeg;
  Eigen::Matrix3d R;
  R.col(0) = std::cos(r) * right0 + std::sin(r) * down0;
  R.col(1) = -std::sin(r) * right0 + std::cos(r) * down0;
  R.col(2) = forward;
  return Rigid(R, Eigen::Vector3d(m.x_m, m.y_m, m.z_m));
}

Eigen::Matrix4d RadarInBody(const MountPose& m) {  // yaw only in the built-in rig
  EXPECT_EQ(m.pitch_deg, 0);
  EXPECT_EQ(m.roll_deg, 0);
  const double c = std::cos(m.yaw_deg * kDeg), s = std::sin(m.yaw_deg * kDeg);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return Rigid(R, Eigen::Vector3d(m.x_m, m.y_m, m.z_m));
}

class EgoRigTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(SmallEgoRig());
    frames_ = new std::vector<SynthFrame>();
    egos_ = new std::vector<Vehicle>();
    {
      EpisodeGenerator generator(*scenario_, 0);
      for (int f = 0; f < kFrames; ++f) {
        generator.Advance();
        frames_->push_back(generator.Make());
      }
    }
    // The same episode simulated again, alone: SUMO is seeded, so the ego drives the same.
    TrafficSimulation sim(*scenario_);
    for (int f = 0; f < kFrames; ++f) {
      egos_->push_back(*sim.Advance(scenario_->sampling.frame_interval_s).ego);
    }
  }
  static void TearDownTestSuite() {
    delete scenario_;
    delete frames_;
    delete egos_;
  }
  static Scenario* scenario_;
  static std::vector<SynthFrame>* frames_;
  static std::vector<Vehicle>* egos_;
};
Scenario* EgoRigTest::scenario_ = nullptr;
std::vector<SynthFrame>* EgoRigTest::frames_ = nullptr;
std::vector<Vehicle>* EgoRigTest::egos_ = nullptr;

// Each frame's radar-to-camera transform is camera <- body(t_camera) <- world <- body(t_radar)
// <- radar, chained here by hand; the camera's world pose likewise.
TEST_F(EgoRigTest, EachFrameChainsTheEgoPosesAtTheRadarsAndTheCamerasTime) {
  const EgoSpec& e = scenario_->ego;
  for (int f = 0; f < kFrames; ++f) {
    const Vehicle& ego = (*egos_)[f];
    EXPECT_GT(ego.speed_mps, 1.0) << "the ego is not driving at frame " << f;
    const Eigen::Matrix4d world_camera =
        BodyInWorld(ego, e.rear_axle_m, e.camera_delay_s) * CameraInBody(e.camera_mount);
    const Eigen::Matrix4d world_radar =
        BodyInWorld(ego, e.rear_axle_m, 0) * RadarInBody(e.radar_mount);
    const FrameEntry& entry = (*frames_)[f].entry;
    ASSERT_TRUE(entry.T_camera_radar && entry.T_world_camera);
    EXPECT_TRUE(test::MatricesNear(*entry.T_world_camera, world_camera, 1e-6)) << f;
    EXPECT_TRUE(
        test::MatricesNear(*entry.T_camera_radar, world_camera.inverse() * world_radar, 1e-9))
        << f;
    // 50 ms at the ego's speed: the two poses differ by that much along its heading.
    const Eigen::Matrix4d rest =
        CameraInBody(e.camera_mount).inverse() * RadarInBody(e.radar_mount);
    EXPECT_NEAR((entry.T_camera_radar->topRightCorner<3, 1>() - rest.topRightCorner<3, 1>()).norm(),
                std::abs(ego.speed_mps * e.camera_delay_s), 1e-6);
  }
}

// The foot of a pole 6 m right of the ego's first position and 60 m ahead (below the camera):
// its image moves right and down frame by frame as the car drives towards it, to where the hand
// projection puts it.
TEST_F(EgoRigTest, AStaticPolesImageMovesAsTheCarDrivesPast) {
  const EgoSpec& e = scenario_->ego;
  const Eigen::Matrix4d first = BodyInWorld((*egos_)[0], e.rear_axle_m, 0);
  const Eigen::Vector4d pole = first * Eigen::Vector4d(60, -6, 0.3, 1);
  const CameraSpec& cam = scenario_->station.camera;
  const double scale = 160.0 / cam.width_px;
  double last_u = -1e9, last_v = -1e9;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::Matrix4d world_camera =
        BodyInWorld((*egos_)[f], e.rear_axle_m, e.camera_delay_s) * CameraInBody(e.camera_mount);
    const Eigen::Vector4d c = world_camera.inverse() * pole;
    ASSERT_GT(c.z(), 1.0);
    // Pixel centres at +0.5 when an image is rescaled (docs/conventions.md).
    const double u = (cam.fx_px * c.x() / c.z() + cam.cx_px + 0.5) * scale - 0.5;
    const double v = (cam.fy_px * c.y() / c.z() + cam.cy_px + 0.5) * scale - 0.5;
    const CameraModel model = cam.Model().Rescaled(scenario_->sampling.image_width_px,
                                                   scenario_->sampling.image_height_px);
    const Eigen::Isometry3d T_camera_world((*(*frames_)[f].entry.T_world_camera).inverse());
    const Eigen::Vector2d uv = ProjectPoint(model, T_camera_world, pole.head<3>()).uv;
    EXPECT_NEAR(uv.x(), u, 1e-6) << f;
    EXPECT_NEAR(uv.y(), v, 1e-6) << f;
    EXPECT_GT(u, last_u + 0.2) << "frame " << f << ": the pole does not move right";
    EXPECT_GT(v, last_v + 0.05) << "frame " << f << ": the pole does not move down";
    last_u = u, last_v = v;
  }
}

// ego-nuscenes' radar is 2D as nuScenes stores it (z = 0), sees the ego's traffic, and reports
// static things too: guard-rail returns at minus the ego's speed along their line of sight.
TEST_F(EgoRigTest, TheRadarIsFlatAndSeesTheStaticWorldMoveBy) {
  int detections = 0, statics = 0;
  for (int f = 0; f < kFrames; ++f) {
    const SynthFrame& frame = (*frames_)[f];
    const Vehicle& ego = (*egos_)[f];
    const Eigen::Matrix4d world_radar =
        BodyInWorld(ego, scenario_->ego.rear_axle_m, 0) * RadarInBody(scenario_->ego.radar_mount);
    const Eigen::Vector3d v_world(ego.speed_mps * std::cos(ego.heading_deg * kDeg),
                                  ego.speed_mps * std::sin(ego.heading_deg * kDeg), 0);
    const Eigen::Vector3d v_radar = world_radar.topLeftCorner<3, 3>().transpose() * v_world;
    for (std::size_t i = 0; i < frame.radar.size(); ++i) {
      const RadarRecord& r = frame.radar[i];
      ++detections;
      EXPECT_EQ(r.position_m.z(), 0.0);
      if (frame.truth.detection_vehicle[i] != 0) continue;
      ++statics;
      // Clutter's own radial speed is drawn with the configured sigma (0.5 m/s by default).
      EXPECT_NEAR(r.vr_mps, -v_radar.dot(r.position_m.normalized()), 2.5);
    }
  }
  EXPECT_GT(detections, 3 * kFrames);
  EXPECT_GT(statics, 0);
}

// ego-nuscenes lines its street with lights, signs and buildings (roadside:). The episode hands
// the one list PlaceRoadside draws from the scenario's seed to the radar: many of its static
// returns lie on those objects' boxes (within the radar's noise), which clutter alone would not
// put there; and the image shows the same objects (Renderer.RoadsideObjectsAre... checks the
// drawing).
TEST_F(EgoRigTest, StaticReturnsComeFromTheRoadsideObjects) {
  const RoadGeometry road(scenario_->road);
  const std::vector<RoadsideObject> objects =
      PlaceRoadside(road, scenario_->roadside,
                    DeriveSeed(scenario_->sampling.seed, Stream::kRoadside, scenario_->episode));
  ASSERT_GT(objects.size(), 100u);
  auto distance_to_box = [](const RoadsideObject& o, const Eigen::Vector2d& p) {
    const double h = o.heading_deg * kDeg;
    const Eigen::Vector2d d = p - o.centre_m;
    const double x = std::abs(d.dot(Eigen::Vector2d(std::cos(h), std::sin(h))));
    const double y = std::abs(d.dot(Eigen::Vector2d(-std::sin(h), std::cos(h))));
    return std::hypot(std::max(0.0, x - o.length_m / 2), std::max(0.0, y - o.width_m / 2));
  };
  int statics = 0, on_objects = 0;
  for (int f = 0; f < kFrames; ++f) {
    const SynthFrame& frame = (*frames_)[f];
    const Eigen::Matrix4d world_radar = BodyInWorld((*egos_)[f], scenario_->ego.rear_axle_m, 0) *
                                        RadarInBody(scenario_->ego.radar_mount);
    for (std::size_t i = 0; i < frame.radar.size(); ++i) {
      if (frame.truth.detection_vehicle[i] != 0) continue;
      ++statics;
      // The radar is flat (z = 0): the point is at the reflection's range in its plane.
      const Eigen::Vector2d p = (world_radar * frame.radar[i].position_m.homogeneous()).head<2>();
      double nearest = 1e9;
      for (const RoadsideObject& o : objects) nearest = std::min(nearest, distance_to_box(o, p));
      on_objects += nearest < 1.0;
    }
  }
  EXPECT_GT(statics, 10 * kFrames);
  EXPECT_GT(on_objects, statics / 3) << on_objects << " of " << statics;
}

// Two frames render at once on two renderers (MakeAsync, what `radcam generate` does): the frames
// are those made one at a time, byte for byte, whichever renderer drew them.
TEST_F(EgoRigTest, FramesRenderedTwoAtATimeAreTheFramesMadeOneByOne) {
  std::vector<SynthFrame> frames;
  {
    EpisodeGenerator generator(*scenario_, 0, kFrames);
    std::deque<std::future<SynthFrame>> rendering;
    for (int f = 0; f < kFrames; ++f) {
      generator.Advance();
      rendering.push_back(generator.MakeAsync());
      if (rendering.size() == 2) {
        frames.push_back(rendering.front().get());
        rendering.pop_front();
      }
    }
    while (!rendering.empty()) {
      frames.push_back(rendering.front().get());
      rendering.pop_front();
    }
    EXPECT_EQ(generator.times().frames, kFrames);
  }
  ASSERT_EQ(frames.size(), frames_->size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const SynthFrame &a = frames[k], &b = (*frames_)[k];
    EXPECT_EQ(a.entry.id, b.entry.id);
    ASSERT_EQ(a.image.size(), b.image.size());
    EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0) << a.entry.id;
    ASSERT_EQ(a.radar.size(), b.radar.size()) << a.entry.id;
    for (std::size_t i = 0; i < a.radar.size(); ++i) {
      EXPECT_EQ(a.radar[i].position_m, b.radar[i].position_m) << a.entry.id;
    }
    EXPECT_EQ(a.truth.detection_vehicle, b.truth.detection_vehicle) << a.entry.id;
    ASSERT_EQ(a.truth.vehicles.size(), b.truth.vehicles.size()) << a.entry.id;
    for (std::size_t i = 0; i < a.truth.vehicles.size(); ++i) {
      EXPECT_EQ(a.truth.vehicles[i].box_u0, b.truth.vehicles[i].box_u0) << a.entry.id;
      EXPECT_EQ(a.truth.vehicles[i].visible_fraction, b.truth.vehicles[i].visible_fraction);
    }
    ASSERT_TRUE(a.entry.T_camera_radar.has_value());
    EXPECT_EQ(*a.entry.T_camera_radar, *b.entry.T_camera_radar) << a.entry.id;
  }
}

}  // namespace
}  // namespace radcam::synth
