#pragma once

// The renderer's triangle soups, built on the CPU (no GL here): the static scene from the road
// and the procedural vehicles. World frame: x east, y north, z up, metres.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "radcam/core/road.h"
#include "radcam/core/roadside.h"
#include "radcam/core/world_state.h"
#include "radcam/render/render_options.h"

namespace radcam::render {

// Surface kinds, one shading model each (shaders.h): keep the numbers in sync.
enum class Material : int {
  kPaint = 0,     // vehicle body paint: diffuse + clear-coat reflection
  kRoad = 1,      // road surface: asphalt, markings, median and verge grass from uv = (s, lateral)
  kTerrain = 2,   // fields and meadows beyond the road, from uv = world x y
  kGlass = 3,     // windows: dark, reflecting the sky
  kLamp = 4,      // head and rear lights: diffuse by day, emissive at night
  kMetal = 5,     // galvanised guardrails
  kRubber = 6,    // tyres, bumpers, trim
  kConcrete = 7,  // gantry steel, posts
  kFoliage = 8,   // tree crowns
  kMatte = 9,     // diffuse only (sign boards, tarpaulins)
};

// The materials whose shading has no sky reflection and no highlight (shaders.h: fresnel0 and
// spec are 0), drawn by a cheaper program.
inline bool IsMatte(Material m) {
  return m == Material::kRubber || m == Material::kConcrete || m == Material::kFoliage ||
         m == Material::kMatte;
}

struct Vertex {
  float position[3];  // world, metres
  float normal[3];    // world, unit
  float colour[3];    // linear albedo (or emission for lamps), 0..1
  float uv[2];        // kRoad: (station, lateral) metres; kTerrain: world x y metres
  float material;     // Material as a float
  std::uint32_t id;   // Vehicle::id, 0 for the scenery
};

using Mesh = std::vector<Vertex>;

// The road's cross-section as the road shader needs it: absolute lateral offsets (metres) of the
// lines of the forward [0] and backward [1] carriageway, all from core's RoadGeometry.
struct CrossSection {
  float lanes_inner[2];     // |LanesInnerEdgeOffset|
  float lanes_outer[2];     // |LanesOuterEdgeOffset|
  float shoulder_outer[2];  // |ShoulderOuterEdgeOffset|
  float verge_outer[2];     // |VergeOuterEdgeOffset|
  int lanes_per_direction;
  float median_half_width;  // half the unpaved central reserve
};
CrossSection CrossSectionOf(const RoadGeometry& road);

// A run of the static mesh drawn or skipped as one: triangles of one kind from one stretch of
// road, with their bounding box for view-frustum culling.
struct StaticBatch {
  std::size_t first = 0, count = 0;  // vertices
  Eigen::Vector3f lo, hi;            // world bounding box, metres
  // Small parts (guardrail posts, rails) are skipped where this size (metres) would project to
  // less than a fraction of a pixel; 0 = always drawn.
  float detail_size_m = 0.0f;
  bool shadow_caster = false;  // gantries and trees also cast planar shadows
  // kRoad, kTerrain, kMatte (every triangle IsMatte), or any other for objects
  Material shading = Material::kPaint;
};

struct StaticScene {
  Mesh mesh;
  std::vector<StaticBatch> batches;
};

// Road surface ribbon (verge to verge), terrain, guardrails, gantries, trees and the roadside
// objects, in batches of about batch_length_m of road.
StaticScene BuildStaticScene(const RoadGeometry& road, const RenderOptions& options,
                             const std::vector<RoadsideObject>& roadside = {},
                             double batch_length_m = 100.0);

// Appends vehicle `v` (its id on every vertex). Every vertex lies inside the vehicle's box:
// length_m x width_m x height_m around centre_m, footprint on centre_m.z(), turned by heading_deg.
// `coarse`: a level of detail for vehicles a few pixels tall (one or two boxes in the class's
// main colours) instead of `style`.
void AppendVehicle(const Vehicle& v, VehicleStyle style, Mesh* mesh, bool coarse = false);

// A vehicle mesh in box coordinates: x, y in [-0.5, 0.5] (front +x, left +y), z in [0, 1].
// Vertices whose colour is negative take the vehicle's body colour.
struct VehicleTemplate {
  Mesh mesh;
};

// Reads an OBJ file (tinyobjloader) into a template; throws radcam::Error naming the file.
VehicleTemplate LoadVehicleObj(const VehicleMeshFile& file);

// Appends the template stretched onto vehicle v's box, with v's id and body colour.
void AppendVehicleTemplate(const Vehicle& v, const VehicleTemplate& t, Mesh* mesh);

// The eight corners of the vehicle's box in world coordinates (bottom four first).
std::vector<Eigen::Vector3d> VehicleBoxCorners(const Vehicle& v);

}  // namespace radcam::render
