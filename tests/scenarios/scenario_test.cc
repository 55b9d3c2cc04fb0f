#include "radcam/scenarios/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "../testing/temp_dir.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"
#include "radcam/core/rigid.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

// A scenario file on disk, so that errors name a real path.
class ScenarioFileTest : public test::TempDirTest {
 protected:
  std::string Write(const std::string& yaml) {
    const std::string path = (dir_ / "scenario.yaml").string();
    std::ofstream(path) << yaml;
    return path;
  }
  std::string ErrorOf(const std::string& yaml) {
    const std::string path = Write(yaml);
    try {
      ScenarioFile::Open(path).Episode(0);
    } catch (const Error& e) {
      std::string message = e.what();
      // Report relative to the file so that expectations stay readable.
      if (message.rfind(path, 0) == 0) message = "FILE" + message.substr(path.size());
      return message;
    }
    return "no error";
  }
};

constexpr const char* kMinimal = "name: minimal\nsampling:\n  seed: 4\n";

GTEST_TEST(Scenario, BuiltinsLoadAndValidate) {
  const auto names = BuiltinScenarioNames();
  for (const char* expected : {"a9-gantry", "a9-gantry-b", "perspectives"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const auto& name : names) {
    const ScenarioFile file = ScenarioFile::Open(name);
    const Scenario first = file.Episode(0);
    EXPECT_EQ(first.name, name);
    for (int e = 1; e < first.sampling.episodes; ++e) EXPECT_NO_THROW(file.Episode(e)) << name << e;
  }
}

// The built-in ego rigs at rest are the recorded rigs: their radar-to-camera transform equals
// the one their calibration files chain, written out here from those files (nuScenes scene-0061
// calibrated_sensor.json: CAM_FRONT^-1 RADAR_FRONT; aiMotive calibration.json:
// RT_sensor_from_body(F_MIDLONGRANGECAM_CL) RT_body_from_sensor(F_LRR_C)), to the mounts'
// rounding (1e-4).
GTEST_TEST(Scenario, EgoRigsAtRestAreTheRecordedCalibrations) {
  const std::pair<const char*, Eigen::Matrix<double, 3, 4>> rigs[] = {
      {"ego-nuscenes",
       (Eigen::Matrix<double, 3, 4>() << 0.002194, -0.999997, 0.000805, 0.024859, -0.005640,
        -0.000817, -0.999984, 1.001309, 0.999982, 0.002190, -0.005641, 1.716767)
           .finished()},
      {"ego-aimotive",
       (Eigen::Matrix<double, 3, 4>() << -0.009917, -0.999937, -0.005234, 0.074136, 0.023475,
        0.005000, -0.999712, 0.898793, 0.999675, -0.010037, 0.023424, 1.875839)
           .finished()},
  };
  for (const auto& [name, recorded] : rigs) {
    const Scenario s = ScenarioFile::Open(name).Episode(0);
    ASSERT_TRUE(s.ego.enabled) << name;
    const Eigen::Matrix4d H = (s.T_ego_camera().inverse() * s.T_ego_radar()).matrix();
    EXPECT_TRUE(test::MatricesNear(H.topRows<3>(), recorded, 1e-4)) << name;
    EXPECT_TRUE(test::MatricesNear(H, s.T_camera_radar().matrix(), 1e-12)) << name;
  }
}

GTEST_TEST(Scenario, DefaultStationLooksAlongTheRoadAtTheTraffic) {
  const Scenario s = ScenarioFile::Open("a9-gantry").Episode(0);
  const CameraModel camera = s.station.camera.Model();
  EXPECT_NEAR(camera.fx, 4266.2, 0.1);
  const Eigen::Isometry3d T_camera_world = s.T_world_camera().inverse();
  const RoadGeometry road(s.road);
  // The forward carriageway's lanes 50 to 250 m ahead are in the image, in its lower part nearer
  // the camera; the horizon (a point 10 km ahead) is in the upper half.
  double previous_v = 1e9;
  for (double ahead : {50.0, 100.0, 150.0, 250.0}) {
    const Eigen::Vector2d p =
        road.PointAt(s.station.station_m + ahead, road.LaneCentreOffset(Carriageway::kForward, 2));
    const Projection pr = ProjectPoint(camera, T_camera_world, Eigen::Vector3d(p.x(), p.y(), 0));
    EXPECT_TRUE(pr.in_image) << ahead << " m: " << pr.uv.transpose();
    EXPECT_LT(pr.uv.y(), previous_v);
    previous_v = pr.uv.y();
  }
  const Projection horizon = ProjectPoint(camera, T_camera_world, Eigen::Vector3d(10000, 0, 0));
  EXPECT_LT(horizon.uv.y(), camera.height / 2.0);
  // Camera height: gantry 8 m + 1 m.
  EXPECT_NEAR(s.T_world_camera().translation().z(), 9.0, 1e-12);
  // The radar's boresight points along the road, 1.5 degrees down.
  const Eigen::Vector3d boresight = s.T_world_radar().linear().col(0);
  EXPECT_NEAR(std::asin(-boresight.z()) * 180 / M_PI, 1.5, 1e-9);
  EXPECT_GT(boresight.x(), 0.99);
}

GTEST_TEST(Scenario, TrueExtrinsicIsRigidAndConsistent) {
  for (const char* name : {"a9-gantry", "a9-gantry-b", "perspectives"}) {
    const Scenario s = ScenarioFile::Open(name).Episode(0);
    const Eigen::Isometry3d H = s.T_camera_radar();
    std::string why;
    EXPECT_TRUE(IsValidRigidTransform(H.matrix(), &why)) << why;
    // A point in front of the radar maps to the same world point through either sensor.
    const Eigen::Vector3d p_radar(80, 2, 0);
    EXPECT_LT((s.T_world_camera() * (H * p_radar) - s.T_world_radar() * p_radar).norm(), 1e-9);
    // Camera and radar look the same way: radar x is roughly camera z.
    EXPECT_GT(H.linear().col(0).z(), 0.95) << name;
  }
}

GTEST_TEST(Scenario, BackwardViewLooksTowardsDecreasingStations) {
  const Scenario s = ScenarioFile::Open("a9-gantry-b").Episode(0);
  const RoadGeometry road(s.road);
  const Eigen::Vector3d optical_axis = s.T_world_camera().linear().col(2);
  const double heading = road.HeadingDegAt(s.station.station_m) * M_PI / 180;
  const Eigen::Vector2d road_dir(std::cos(heading), std::sin(heading));
  EXPECT_LT(optical_axis.head<2>().normalized().dot(road_dir), -0.99);
}

GTEST_TEST(Scenario, EpisodesDrawTheirOwnValuesReproducibly) {
  const ScenarioFile file = ScenarioFile::Open("perspectives");
  const Scenario a = file.Episode(0), b = file.Episode(1), a_again = file.Episode(0);
  ASSERT_FALSE(a.drawn.empty());
  EXPECT_EQ(a.drawn.size(), a_again.drawn.size());
  for (std::size_t i = 0; i < a.drawn.size(); ++i) {
    EXPECT_EQ(a.drawn[i].path, a_again.drawn[i].path);
    EXPECT_EQ(a.drawn[i].value, a_again.drawn[i].value);
  }
  EXPECT_NE(a.station.gantry_height_m, b.station.gantry_height_m);
  EXPECT_EQ(a.station.gantry_height_m, a_again.station.gantry_height_m);
  // The recorded value is the value used.
  for (const auto& d : a.drawn) {
    if (d.path == "station.gantry_height_m") {
      EXPECT_EQ(std::stod(d.value), a.station.gantry_height_m);
    }
  }
  // Another seed, other draws.
  ScenarioFile reseeded = ScenarioFile::Open("perspectives");
  reseeded.Set("sampling.seed=99");
  EXPECT_NE(reseeded.Episode(0).station.gantry_height_m, a.station.gantry_height_m);
  EXPECT_THROW(file.Episode(a.sampling.episodes), Error);
}

GTEST_TEST(Scenario, ResolvedScenarioWritesBackAndReloadsIdentically) {
  const Scenario s = ScenarioFile::Open("perspectives").Episode(3);
  const std::string yaml = ToYaml(s);
  const Scenario back = ScenarioFile::FromString(yaml, "resolved.yaml").Episode(0);
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.road.lanes_per_direction, s.road.lanes_per_direction);
  EXPECT_EQ(back.road.curve_radius_m, s.road.curve_radius_m);
  EXPECT_EQ(back.station.camera.pose.yaw_deg, s.station.camera.pose.yaw_deg);
  EXPECT_EQ(back.traffic.classes.bus.colours, s.traffic.classes.bus.colours);
  EXPECT_TRUE(back.drawn.empty());
  EXPECT_TRUE(
      test::MatricesNear(back.T_camera_radar().matrix(), s.T_camera_radar().matrix(), 1e-15));
}

TEST_F(ScenarioFileTest, OverridesChangeValues) {
  ScenarioFile file = ScenarioFile::Open(Write(kMinimal));
  file.Set("road.lanes_per_direction=3");
  file.Set("station.camera.pose.pitch_deg={uniform: [4, 5]}");
  const Scenario s = file.Episode(0);
  EXPECT_EQ(s.road.lanes_per_direction, 3);
  EXPECT_GE(s.station.camera.pose.pitch_deg, 4);
  EXPECT_LE(s.station.camera.pose.pitch_deg, 5);
  ASSERT_EQ(s.drawn.size(), 1u);
  EXPECT_EQ(s.drawn[0].path, "station.camera.pose.pitch_deg");
}

TEST_F(ScenarioFileTest, UnknownKeyNamesFileLineAndKey) {
  EXPECT_EQ(
      ErrorOf(
          "name: x\nroad:\n  lanes_per_direction: 3\n  lane_widht_m: 3.5\nsampling: {seed: 1}\n"),
      "FILE:4: road.lane_widht_m: unknown key 'lane_widht_m' in road (known keys: alignment, "
      "curve_direction, curve_radius_m, drive_left, hard_shoulder_width_m, inner_edge_strip_m, "
      "lane_width_m, lanes_per_direction, length_m, median_barrier, median_width_m, "
      "outer_barriers, polyline_m, verge_width_m)");
}

TEST_F(ScenarioFileTest, WrongTypeNamesFileLineKeyAndValue) {
  EXPECT_EQ(ErrorOf("name: x\nsampling:\n  seed: 1\n  frames_per_episode: many\n"),
            "FILE:4: sampling.frames_per_episode: expected an integer, got 'many'");
}

TEST_F(ScenarioFileTest, NegativeLaneCountNamesFileLineKeyAndValue) {
  EXPECT_EQ(ErrorOf("name: x\nroad:\n  lanes_per_direction: -2\nsampling:\n  seed: 1\n"),
            "FILE:3: road.lanes_per_direction must be in [1, 8], got -2");
}

TEST_F(ScenarioFileTest, MissingRequiredFieldNamesFileLineAndKey) {
  EXPECT_EQ(ErrorOf("name: x\nsampling:\n  frames_per_episode: 5\n"),
            "FILE:2: sampling: missing required key 'seed'");
  EXPECT_EQ(ErrorOf("sampling:\n  seed: 5\n"), "FILE: missing required key 'name'");
}

TEST_F(ScenarioFileTest, UnparseableYamlNamesFileLineAndColumn) {
  EXPECT_EQ(ErrorOf("name: x\nroad: {lanes_per_direction: 3\nsampling:\n  seed: 1\n"),
            "FILE:3:9: YAML syntax error: end of map flow not found");
}

TEST_F(ScenarioFileTest, OutOfRangeValuesAndBadOverridesAreNamed) {
  EXPECT_EQ(ErrorOf("name: x\nsampling:\n  seed: 1\n  supersampling: 5\n"),
            "FILE:4: sampling.supersampling must be in [1, 4], got 5");
  EXPECT_EQ(ErrorOf("name: x\nstation:\n  station_m: 5000\nsampling: {seed: 1}\n"),
            "FILE:3: station.station_m must be in [0, 1200] metres (the road's length), got 5000");
  EXPECT_EQ(
      ErrorOf(
          "name: x\ntraffic:\n  classes:\n    bus: {colours: ['#12345']}\nsampling: {seed: 1}\n"),
      "FILE:4: traffic.classes.bus.colours[0] must be \"#rrggbb\", got '#12345'");
  ScenarioFile file = ScenarioFile::Open(Write(kMinimal));
  file.Set("traffic.step_length_s=0");
  try {
    file.Episode(0);
    FAIL() << "a zero step length was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "--set traffic.step_length_s=0: traffic.step_length_s must be in [0.001, 1] "
                 "seconds, got 0");
  }
  EXPECT_EQ(ErrorOf("name: x\nstation:\n  radar:\n    model:\n      azimuth_fov_deg: "
                    "200\nsampling: {seed: 1}\n"),
            "FILE:5: station.radar.model.azimuth_fov_deg must be in (0, 180] degrees, got 200");
  EXPECT_EQ(ErrorOf("name: x\nstation:\n  radar:\n    model:\n      rcs_by_class: {lorry: "
                    "{mean_dbsm: 3}}\nsampling: {seed: 1}\n"),
            "FILE:5: station.radar.model.rcs_by_class.lorry: unknown key 'lorry' in "
            "station.radar.model.rcs_by_class (known keys: bus, car, truck, truck_trailer, van)");
  EXPECT_THROW(ScenarioFile::Open("no-such-scenario"), Error);
}

// An ego rig's mistakes, each named by the file's line and the field: a sensor off the car, a
// lane the road does not have, a drive longer than the road, a user network without a route for
// the ego.
TEST_F(ScenarioFileTest, BadEgoRigsNameFileLineAndField) {
  const std::string head =
      "name: x\nsampling: {seed: 1, frame_interval_s: 0.5, frames_per_episode: 20}\n";
  EXPECT_EQ(ErrorOf(head + "ego:\n  enabled: true\n  camera_mount: {x_m: 9, z_m: 1.5}\n"),
            "FILE:5: ego.camera_mount.x_m is 9, outside the ego's hull grown by 0.5 m (-1.5 to 4.4 "
            "metres in the body frame)");
  EXPECT_EQ(
      ErrorOf(head + "ego:\n  enabled: true\n  radar_mount:\n    z_m: -0.3\n"),
      "FILE:6: ego.radar_mount.z_m is -0.3, outside the ego's hull grown by 0.5 m (0.1 to 2.1 "
      "metres in the body frame)");
  EXPECT_EQ(ErrorOf(head + "ego:\n  enabled: true\n  depart_lane: 4\n"),
            "FILE:5: ego.depart_lane must be in [0, 3] (a lane of the forward carriageway, 0 the "
            "outermost), got 4");
  EXPECT_EQ(
      ErrorOf("name: x\nsampling: {seed: 1}\nego:\n  enabled: true\n  desired_speed_kmh: 120\n"),
      "FILE:5: ego.desired_speed_kmh (120) over sampling.frames_per_episode x "
      "sampling.frame_interval_s drives the ego up to 3333 m from ego.depart_m 50, beyond "
      "the road's end at 1200 m: lengthen road.length_m or shorten the episode");
  const std::string net = (dir_ / "user.net.xml").string();
  std::ofstream(net) << "<net/>\n";
  EXPECT_EQ(ErrorOf(head + "sumo_net_file: " + net +
                    "\ntraffic: {flow_forward_veh_h: 0, forward_route: [], "
                    "backward_route: [a]}\nego:\n  enabled: true\n"),
            "FILE:6: ego.enabled: with sumo_net_file the ego drives traffic.forward_route, which "
            "is empty");
  // Disabled, the same keys are not checked against a car: stations stay as they were.
  EXPECT_EQ(ErrorOf(head + "ego:\n  camera_mount: {x_m: 9}\n"), "no error");
}

// The environment's camera effects and the camera's distortion list are the renderer's and the
// dataset's own: same ranges, same messages, same 4-or-5 coefficient lists.
TEST_F(ScenarioFileTest, SharesTheRenderersAndTheDatasetsVocabulary) {
  EXPECT_EQ(ErrorOf("name: x\nenvironment:\n  vignetting: 1\nsampling: {seed: 1}\n"),
            "FILE:3: environment.vignetting must be in [0, 1), got 1");
  EXPECT_EQ(ErrorOf("name: x\nenvironment: {noise_sigma: -1}\nsampling: {seed: 1}\n"),
            "FILE:2: environment.noise_sigma must be in [0, 50] grey levels, got -1");
  EXPECT_EQ(ErrorOf("name: x\nstation:\n  camera:\n    distortion: [0.1, 0.01, 0]\n"
                    "sampling: {seed: 1}\n"),
            "FILE:4: station.camera.distortion must list 4 or 5 coefficients (k1 k2 p1 p2 [k3]), "
            "got 3");
  const Scenario s = ScenarioFile::Open(Write("name: x\nstation:\n  camera:\n    distortion: "
                                              "[-0.2, 0.05, 0.001, -0.002]\n"
                                              "environment: {exposure_ev: 0.5, blur_px: 0.7}\n"
                                              "sampling: {seed: 1}\n"))
                         .Episode(0);
  const Distortion d = s.station.camera.Model().distortion;
  EXPECT_EQ(d.k1, -0.2);
  EXPECT_EQ(d.k2, 0.05);
  EXPECT_EQ(d.p1, 0.001);
  EXPECT_EQ(d.p2, -0.002);
  EXPECT_EQ(d.k3, 0.0);
  EXPECT_EQ(s.environment.effects.exposure_ev, 0.5);
  EXPECT_EQ(s.environment.effects.blur_px, 0.7);
  EXPECT_EQ(s.environment.effects.noise_sigma, CameraEffects{}.noise_sigma);
}

}  // namespace
}  // namespace radcam
