#include "meshes.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace radcam::render {
namespace {

// Every vertex of every class and body variant lies inside the vehicle's box, and the mesh
// reaches the box's top (so a roof-centre projection lands on the vehicle).
GTEST_TEST(RenderMeshes, VehiclesStayInsideTheirBox) {
  const VehicleClass classes[] = {VehicleClass::kCar, VehicleClass::kVan, VehicleClass::kTruck,
                                  VehicleClass::kTruckTrailer, VehicleClass::kBus};
  const double sizes[5][3] = {
      {4.6, 1.8, 1.5}, {6.5, 2.16, 2.86}, {7.1, 2.4, 2.4}, {18.75, 2.55, 4.0}, {14.0, 2.6, 4.0}};
  for (int c = 0; c < 5; ++c) {
    for (std::uint32_t variant = 0; variant < 6; ++variant) {
      for (VehicleStyle style : {VehicleStyle::kDetailed, VehicleStyle::kBox}) {
        Vehicle v;
        v.id = 7;
        v.vehicle_class = classes[c];
        v.body_variant = variant;
        v.length_m = sizes[c][0], v.width_m = sizes[c][1], v.height_m = sizes[c][2];
        v.centre_m = {120.0, -35.0, 0.2};
        v.heading_deg = 33.0;
        Mesh mesh;
        AppendVehicle(v, style, &mesh);
        ASSERT_FALSE(mesh.empty());
        ASSERT_EQ(mesh.size() % 3, 0u);
        double top = -1e9;
        for (const Vertex& x : mesh) {
          EXPECT_EQ(x.id, 7u);
          const Eigen::Vector3d p(x.position[0], x.position[1], x.position[2]);
          const Eigen::Vector3d d = p - v.centre_m;
          const double along = d.head<2>().dot(v.Forward()), across = d.head<2>().dot(v.Left());
          const double tol = 1e-4;
          EXPECT_LE(std::abs(along), v.length_m / 2 + tol) << ToString(v.vehicle_class);
          EXPECT_LE(std::abs(across), v.width_m / 2 + tol) << ToString(v.vehicle_class);
          EXPECT_GE(d.z(), -tol);
          EXPECT_LE(d.z(), v.height_m + tol);
          top = std::max(top, d.z());
          EXPECT_NEAR(Eigen::Vector3d(x.normal[0], x.normal[1], x.normal[2]).norm(), 1.0, 1e-5);
        }
        EXPECT_NEAR(top, v.height_m, 1e-4) << ToString(v.vehicle_class);
      }
    }
  }
}

GTEST_TEST(RenderMeshes, BoxCornersSpanLengthWidthHeight) {
  Vehicle v;
  v.centre_m = {10, 20, 0};
  v.heading_deg = 90;  // north
  v.length_m = 4, v.width_m = 2, v.height_m = 1.5;
  const auto c = VehicleBoxCorners(v);
  ASSERT_EQ(c.size(), 8u);
  EXPECT_NEAR(c[0].x(), 9.0, 1e-12);  // front left: +y forward, -x left
  EXPECT_NEAR(c[0].y(), 22.0, 1e-12);
  EXPECT_NEAR(c[4].z(), 1.5, 1e-12);
  EXPECT_NEAR((c[0] - c[3]).norm(), 4.0, 1e-12);
  EXPECT_NEAR((c[0] - c[1]).norm(), 2.0, 1e-12);
}

// The road ribbon puts a vertex column on every line of core's cross-section.
GTEST_TEST(RenderMeshes, RoadRibbonFollowsRoadGeometry) {
  RoadSpec spec;
  spec.alignment = Alignment::kArc;
  spec.length_m = 600;
  spec.curve_radius_m = 900;
  const RoadGeometry road(spec);
  RenderOptions o;
  o.trees = false;
  const StaticScene scene = BuildStaticScene(road, o);
  const Mesh& mesh = scene.mesh;
  std::size_t covered = 0;
  for (const StaticBatch& b : scene.batches) {
    EXPECT_FALSE(b.shadow_caster);  // no gantries, no trees
    EXPECT_EQ(b.first, covered);
    covered += b.count;
    for (std::size_t i = b.first; i < b.first + b.count; ++i) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(mesh[i].position[k], b.lo[k]);
        EXPECT_LE(mesh[i].position[k], b.hi[k]);
      }
    }
  }
  EXPECT_EQ(covered, mesh.size());
  EXPECT_GT(scene.batches.size(), 10u);
  const double lines[] = {road.LanesInnerEdgeOffset(Carriageway::kForward),
                          road.LanesOuterEdgeOffset(Carriageway::kBackward),
                          road.ShoulderOuterEdgeOffset(Carriageway::kForward),
                          road.VergeOuterEdgeOffset(Carriageway::kBackward)};
  for (double lateral : lines) {
    int found = 0;
    for (const Vertex& x : mesh) {
      if (x.material != static_cast<float>(Material::kRoad)) continue;
      if (std::abs(x.uv[1] - lateral) > 1e-4) continue;
      ++found;
      const Eigen::Vector2d p = road.PointAt(x.uv[0], lateral);
      EXPECT_NEAR(p.x(), x.position[0], 1e-3);
      EXPECT_NEAR(p.y(), x.position[1], 1e-3);
      EXPECT_EQ(x.position[2], 0.0f);
    }
    EXPECT_GT(found, 100) << "lateral " << lateral;
  }
  o.gantry_stations_m = {100.0};
  o.trees = true;
  int casters = 0;
  for (const StaticBatch& b : BuildStaticScene(road, o).batches) casters += b.shadow_caster;
  EXPECT_GT(casters, 0);
}

// The matte surfaces (no sky reflection, no highlight) come in batches of their own, which a
// cheaper program draws: none of them in another object batch, nothing else in theirs.
GTEST_TEST(RenderMeshes, MatteSurfacesComeInBatchesOfTheirOwn) {
  RoadSpec spec;
  spec.length_m = 600;
  const RoadGeometry road(spec);
  RenderOptions o;
  o.gantry_stations_m = {100.0};
  o.trees = true;
  RoadsideObject building;
  building.kind = RoadsideKind::kBuilding;
  building.centre_m = road.PointAt(200, 40);
  building.length_m = 20;
  building.width_m = 10;
  building.height_m = 12;
  RoadsideObject sign;
  sign.kind = RoadsideKind::kSign;
  sign.centre_m = road.PointAt(300, 20);
  const StaticScene scene = BuildStaticScene(road, o, {building, sign});
  int matte_batches = 0, other_batches = 0;
  std::size_t matte_vertices = 0, shiny_vertices = 0;
  for (const StaticBatch& b : scene.batches) {
    if (b.shading == Material::kRoad || b.shading == Material::kTerrain) continue;
    const bool matte_batch = b.shading == Material::kMatte;
    (matte_batch ? matte_batches : other_batches) += 1;
    for (std::size_t i = b.first; i < b.first + b.count; ++i) {
      const bool matte = IsMatte(static_cast<Material>(static_cast<int>(scene.mesh[i].material)));
      ASSERT_EQ(matte, matte_batch) << "vertex " << i << " of material " << scene.mesh[i].material
                                    << " in a batch of " << static_cast<int>(b.shading);
      (matte ? matte_vertices : shiny_vertices) += 1;
    }
  }
  EXPECT_GT(matte_batches, 0);
  EXPECT_GT(other_batches, 0);  // the guardrails' galvanised steel
  EXPECT_GT(matte_vertices, shiny_vertices) << "trees, posts, gantry steel and walls are matte";
}

}  // namespace
}  // namespace radcam::render
