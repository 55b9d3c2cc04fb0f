#pragma once

// What the renderer draws and how the camera sees it (docs/renderer.md). Defaults inline, units in
// the comments; Validate() names the field and the bad value.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "radcam/core/camera_effects.h"
#include "radcam/core/validator.h"
#include "radcam/core/world_state.h"

namespace radcam::render {

// How vehicles are drawn. kDetailed: procedural meshes per class (cabin, windows, wheels, lights)
// inside each vehicle's length x width x height box. kBox: the box itself (ground-truth checks).
enum class VehicleStyle { kDetailed, kBox };

// A vehicle mesh from a Wavefront OBJ file, drawn for every vehicle of one class instead of the
// procedural mesh. Its bounding box is stretched onto each vehicle's length x width x height
// box. Axes after loading: +x the vehicle's front, +y its left, +z up (y_up converts a y-up
// file with +x forward: (x, y, z) -> (x, -z, y)). Materials by name (case-insensitive):
// "glass"/"window" -> glass, "light"/"lamp" -> lights, "tyre"/"tire"/"wheel"/"rubber" -> tyres,
// "body"/"paint" (or no material) -> the vehicle's colour; any other uses its diffuse Kd.
struct VehicleMeshFile {
  VehicleClass vehicle_class = VehicleClass::kCar;
  std::string path;
  bool y_up = false;
};

// Lighting and weather presets applied by WithPreset().
enum class Preset { kDay, kOvercast, kHaze, kFog, kDusk, kNight };
inline constexpr int kNumPresets = 6;
// "day", "overcast", "haze", "fog", "dusk", "night".
std::string_view ToString(Preset p);

struct RenderOptions {
  // Anti-aliasing of the colour image (the instance buffer is always one sample per pixel, at
  // the pixel centre). samples: multisample samples per pixel, [1, 16] and at most what the GL
  // offers (llvmpipe: 4; its multisampled path costs about 3x). supersampling: the colour image
  // is rendered at this factor per side and box-filtered down, [1, 4] (costs factor^2, and also
  // smooths textures). Both 1 by default: the main path renders at 1920x1200 and resizes.
  int samples = 1;
  int supersampling = 1;
  // With supersampling (and no multisampling): the road, the terrain and the sky are shaded once
  // per output pixel (their procedural textures filter themselves over the pixel's footprint),
  // only the vehicles and objects and every edge between surfaces once per sample. The same
  // picture within about a grey level (docs/renderer.md, "Ground per pixel") at a fraction of
  // the fragment work; false: every sample shaded.
  bool ground_per_pixel = true;

  // Sun position from local solar time at the site.
  double time_of_day_h = 11.0;  // local solar time, hours, [0, 24)
  int day_of_year = 172;        // 1 .. 366, sets the sun's declination
  double latitude_deg = 48.2;   // site latitude, degrees, [-90, 90] (A9 near Munich)

  // Weather.
  double overcast = 0.0;  // cloud cover, 0 (clear, direct sun and shadows) .. 1 (overcast)
  // Meteorological visibility (5 % contrast, Koschmieder): the fog extinction is 3.912 / V.
  // Metres, > 0; large values (e.g. 1e6) are clear air.
  double fog_visibility_m = 8000.0;
  bool shadows = true;  // planar shadows of vehicles and gantries on the ground
  // 0: a dry road; 1: wet after rain. The asphalt darkens (water fills its pores) and mirrors the
  // sky by Fresnel's law for water (2 % at normal incidence, most of it at the grazing angles a
  // camera at car height sees far road under), so the far road brightens towards the sky's
  // colour and the near one darkens, as on a wet carriageway. The markings stay matt.
  double road_wetness = 0.0;

  // Camera effects, in this order: exposure and vignetting (in the shader; vignetting by field
  // angle, so it is the same with or without distortion), lens distortion (if the camera has
  // it), blur, sensor noise. The scenario's environment block holds the same struct.
  CameraEffects effects;

  // Headlights and rear lights: emitted radiance relative to the daylight sun (0 = off; negative =
  // automatic: on when the sun is less than 6 degrees above the horizon).
  double vehicle_lights = -1.0;
  // The low beams of the car that carries the camera (WorldState::ego), lighting the road and
  // what stands on it ahead: 1 is a car's dipped headlights, 0 off; negative = automatic (on with
  // the vehicle lights, at full strength once the sun is 6 degrees below the horizon).
  double ego_headlights = -1.0;

  VehicleStyle vehicle_style = VehicleStyle::kDetailed;
  // OBJ meshes replacing the procedural ones for some classes (kDetailed only); read when the
  // Renderer is built, which throws radcam::Error naming a file it cannot read.
  std::vector<VehicleMeshFile> vehicle_meshes;

  // Scenery.
  std::vector<double> gantry_stations_m;  // sign gantries across the road, stations in metres
  bool trees = true;                      // groups of trees beyond the verges
  std::uint64_t scenery_seed = 7;         // tree places, asphalt patches (not per frame)

  // The OpenGL core-profile version requested from OSMesa, at least 3.3.
  int gl_major_version = 3;
  int gl_minor_version = 3;

  // False with *why naming the field and its value, e.g. "render.samples must be in [1, 16], got
  // 0".
  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;
  // Throws radcam::Error with the IsValid message.
  void Validate() const;
};

// `base` with the lighting and weather of the preset (time of day, overcast, fog, exposure); the
// camera effects and scenery of `base` are kept.
RenderOptions WithPreset(RenderOptions base, Preset preset);

// `base` with the lighting, weather and camera effects drawn at random from `seed` (documented
// ranges in docs/renderer.md): a preset, then time of day, visibility, exposure, noise and blur
// jittered around it. The same seed gives the same options.
RenderOptions Randomized(const RenderOptions& base, std::uint64_t seed);

}  // namespace radcam::render
