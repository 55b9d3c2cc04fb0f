#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "meshes.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"
#include "radcam/render/renderer.h"

namespace radcam::render {
namespace {

// A wedge in vehicle axes (+x front, z up): full height at the back, none at the front; its two
// triangular sides are windows.
std::string WriteWedge() {
  const std::string dir = ::testing::TempDir();
  const std::string obj = dir + "/radcam_wedge.obj", mtl = dir + "/radcam_wedge.mtl";
  std::ofstream(mtl) << "newmtl body\nKd 0.5 0.5 0.5\nnewmtl window\nKd 0.1 0.1 0.1\n";
  std::ofstream(obj) << "mtllib radcam_wedge.mtl\n"
                        "v -2 -1 0\nv -2 1 0\nv 2 -1 0\nv 2 1 0\nv -2 -1 3\nv -2 1 3\n"
                        "usemtl body\n"
                        "f 1 3 4 2\n"  // bottom
                        "f 1 2 6 5\n"  // back
                        "f 5 6 4 3\n"  // sloped top
                        "usemtl window\n"
                        "f 1 5 3\nf 2 4 6\n";
  return obj;
}

GTEST_TEST(RenderObjMesh, LoadsIntoTheVehicleBox) {
  const VehicleTemplate t = LoadVehicleObj({VehicleClass::kCar, WriteWedge(), false});
  ASSERT_EQ(t.mesh.size(), 3u * (2 + 2 + 2 + 1 + 1));
  int glass = 0;
  for (const Vertex& v : t.mesh) {
    EXPECT_GE(v.position[0], -0.5f - 1e-6f);
    EXPECT_LE(v.position[0], 0.5f + 1e-6f);
    EXPECT_GE(v.position[2], 0.0f);
    EXPECT_LE(v.position[2], 1.0f + 1e-6f);
    glass += v.material == static_cast<float>(Material::kGlass);
  }
  EXPECT_EQ(glass, 6);
  Vehicle car;
  car.id = 3;
  car.length_m = 4.4, car.width_m = 1.8, car.height_m = 1.5;
  car.centre_m = {10, 5, 0};
  car.heading_deg = 90;
  Mesh mesh;
  AppendVehicleTemplate(car, t, &mesh);
  ASSERT_EQ(mesh.size(), t.mesh.size());
  double top_y = 0;
  for (const Vertex& v : mesh) {
    EXPECT_EQ(v.id, 3u);
    EXPECT_NEAR(std::abs(v.position[0] - 10.0), 0.45, 0.451);  // width 1.8 along x
    if (v.position[2] > 1.49f) top_y = v.position[1];
  }
  EXPECT_NEAR(top_y, 5.0 - 2.2, 1e-5) << "the tall end is the back (heading north: -y)";
}

GTEST_TEST(RenderObjMesh, RendererDrawsTheFileInsteadOfTheProceduralCar) {
  const RoadGeometry road{RoadSpec{}};
  RenderOptions o;
  o.effects.noise_sigma = 0;
  o.trees = false;
  o.vehicle_meshes = {{VehicleClass::kCar, WriteWedge(), false}};
  Renderer renderer(road, o);
  const CameraModel camera =
      CameraModel::FromFocalLength(25.0, 5.86, 1920, 1200).Rescaled(480, 300);
  const Eigen::Isometry3d pose = LookAlong({300.0, -0.5, 9.0}, 0.0, 5.0);
  WorldState w;
  Vehicle car;
  car.id = 9;
  car.length_m = 4.6, car.width_m = 1.8, car.height_m = 1.5;
  const Eigen::Vector2d p = road.PointAt(340.0, road.LaneCentreOffset(Carriageway::kForward, 3));
  car.centre_m = {p.x(), p.y(), 0.0};
  car.heading_deg = 0;
  w.vehicles = {car};
  const RenderResult r = renderer.Render(w, camera, pose, 1);
  auto id_at = [&](double along, double height) {
    const Projection q =
        ProjectPoint(camera, pose, car.centre_m + Eigen::Vector3d(along, 0, height));
    return r.instance_ids.at<int>(static_cast<int>(std::floor(q.uv.y() + 0.5)),
                                  static_cast<int>(std::floor(q.uv.x() + 0.5)));
  };
  EXPECT_EQ(id_at(-2.2, 1.4), 9) << "the wedge is full height at the back";
  EXPECT_EQ(id_at(1.0, 1.4), 0) << "and low at the front";
  EXPECT_EQ(id_at(0.0, 1.5), 0) << "its middle is below the roof line";
  // The procedural car's roof centre is there.
  RenderOptions plain = o;
  plain.vehicle_meshes.clear();
  Renderer procedural(road, plain);
  const RenderResult r2 = procedural.Render(w, camera, pose, 1);
  const Projection q = ProjectPoint(camera, pose, car.centre_m + Eigen::Vector3d(0.0, 0, 1.5));
  EXPECT_EQ(r2.instance_ids.at<int>(static_cast<int>(std::floor(q.uv.y() + 0.5)),
                                    static_cast<int>(std::floor(q.uv.x() + 0.5))),
            9);
}

GTEST_TEST(RenderObjMesh, UnreadableFileIsAClearError) {
  RenderOptions o;
  o.vehicle_meshes = {{VehicleClass::kBus, "/nonexistent/bus.obj", false}};
  try {
    Renderer r(RoadGeometry{RoadSpec{}}, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/bus.obj (bus) cannot be read"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace radcam::render
