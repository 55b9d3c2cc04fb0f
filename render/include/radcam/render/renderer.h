#pragma once

// The off-screen renderer: OSMesa (llvmpipe), no window system. One Renderer owns one OpenGL
// context and the static scene built from the road; Render() draws one WorldState through one
// camera (docs/renderer.md).

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/road.h"
#include "radcam/core/roadside.h"
#include "radcam/core/world_state.h"
#include "radcam/render/render_options.h"

namespace radcam::render {

// How much of one vehicle the camera sees. Pixels are those of the output image (after lens
// distortion); a pixel belongs to a vehicle when the vehicle covers the pixel's centre.
struct VehicleVisibility {
  std::uint32_t id = 0;
  int visible_pixels = 0;     // pixels showing this vehicle in instance_ids
  int unoccluded_pixels = 0;  // pixels it would cover inside the image if nothing hid it
  // visible_pixels / unoccluded_pixels, 0 when the vehicle is outside the image. For a distorted
  // camera both counts are taken on the undistorted render the output is resampled from.
  double visible_fraction = 0.0;
  cv::Rect box;  // bounding box of the visible pixels (empty when none)
};

struct RenderResult {
  cv::Mat bgr;           // CV_8UC3, BGR, top row first, camera width x height
  cv::Mat instance_ids;  // CV_32S, Vehicle::id per pixel, 0 = no vehicle, same size
  // One entry per vehicle of the WorldState, in its order.
  std::vector<VehicleVisibility> visibility;
};

// Wall time of the phases of the last Render() (milliseconds), for benchmarks (bench/generate's
// profile). llvmpipe draws asynchronously: draw_ms ends with a glFinish, so that it holds the
// vertex work, rasterisation and fragment shading, and readback_ms only the copies.
struct FrameTimings {
  double meshes_ms = 0;      // culling, vehicle meshes, upload
  double ground_ms = 0;      // the ground pass and its read-back (ground per pixel only)
  double draw_ms = 0;        // the colour pass: sky, scene, shadows (geometry and fragments)
  double readback_ms = 0;    // multisample resolve, colour (and single-pass ids) read-back
  double instance_ms = 0;    // instance-id pass and read-back (supersampled or distorted only)
  double coverage_ms = 0;    // per-vehicle unoccluded coverage (occlusion queries)
  double filter_ms = 0;      // RGBA to BGR and the supersampling's box filter
  double effects_ms = 0;     // distortion resampling, blur, noise
  double visibility_ms = 0;  // per-vehicle visible pixels and boxes from the instance buffer

  double total_ms() const {
    return meshes_ms + ground_ms + draw_ms + readback_ms + instance_ms + coverage_ms + filter_ms +
           effects_ms + visibility_ms;
  }
  FrameTimings& operator+=(const FrameTimings& o) {
    meshes_ms += o.meshes_ms, ground_ms += o.ground_ms, draw_ms += o.draw_ms,
        readback_ms += o.readback_ms;
    instance_ms += o.instance_ms, coverage_ms += o.coverage_ms, filter_ms += o.filter_ms;
    effects_ms += o.effects_ms, visibility_ms += o.visibility_ms;
    return *this;
  }
};

class Renderer {
 public:
  // Creates the OSMesa context and the static scene (road, markings, barriers, terrain, gantries,
  // trees, and the roadside objects the radar model also reflects). Throws radcam::Error when the
  // options are invalid or no context can be created.
  Renderer(const RoadGeometry& road, const RenderOptions& options,
           const std::vector<RoadsideObject>& roadside = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RenderOptions& options() const;

  // Draws `world` seen by `camera` at pose T_camera_world (world -> OpenCV camera frame, x right,
  // y down, z forward; metres). `seed` drives the per-frame randomness (sensor noise): the same
  // inputs and seed give byte-identical results. Throws radcam::Error for an invalid camera (e.g.
  // a zero width) or a size beyond what the GL can render.
  RenderResult Render(const WorldState& world, const CameraModel& camera,
                      const Eigen::Isometry3d& T_camera_world, std::uint64_t seed);

  // The number of triangles of the static scene (for the benchmark).
  int StaticTriangleCount() const;
  // Phases of the last Render(), and the triangles it drew (static + vehicles, colour pass).
  const FrameTimings& LastFrameTimings() const;
  int LastTriangleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The pose of a camera at `position_m` (world) looking along the compass direction `heading_deg`
// (counter-clockwise from +x, as Vehicle::heading_deg), pitched down by `pitch_down_deg` and
// rolled by `roll_deg` about its optical axis: T_camera_world, ready for Render().
Eigen::Isometry3d LookAlong(const Eigen::Vector3d& position_m, double heading_deg,
                            double pitch_down_deg, double roll_deg = 0.0);

}  // namespace radcam::render
