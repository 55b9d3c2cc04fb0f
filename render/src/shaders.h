#pragma once

// GLSL 3.30 core sources. Material numbers follow meshes.h.

namespace radcam::render::shaders {

inline constexpr const char* kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;  // world, metres
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
layout(location = 3) in vec2 a_uv;
layout(location = 4) in float a_material;
layout(location = 5) in uint a_id;
uniform mat4 u_view_proj;     // world -> clip
uniform int u_shadow;         // 1: flatten onto the ground along the sun (planar shadow)
uniform vec3 u_sun_dir;       // unit, towards the sun
out vec3 v_world;
out vec3 v_normal;
out vec3 v_colour;
out vec2 v_uv;
flat out int v_material;
flat out uint v_id;
void main() {
  vec3 p = a_position;
  if (u_shadow == 1) {
    p -= u_sun_dir * (max(p.z, 0.0) / u_sun_dir.z);
    p.z = 0.015;
  }
  v_world = p;
  v_normal = a_normal;
  v_colour = a_colour;
  v_uv = a_uv;
  v_material = int(a_material + 0.5);
  v_id = a_id;
  gl_Position = u_view_proj * vec4(p, 1.0);
}
)";

// Shared by the scene and the sky: the sky's radiance, fog, tone mapping, vignetting.
inline constexpr const char* kCommon = R"(
uniform vec3 u_camera_pos;     // world, metres
uniform vec3 u_sun_dir;        // unit, towards the sun
uniform vec3 u_sun_radiance;   // direct sun on a surface facing it
uniform vec3 u_sky_zenith;
uniform vec3 u_sky_horizon;
uniform vec3 u_ambient;        // sky light on an up-facing surface
uniform float u_sun_disc;      // brightness of the sun's disc (0 when overcast or set)
uniform float u_fog_extinction;  // 1/metres
uniform float u_exposure;      // radiance multiplier (2^ev)
uniform float u_vignette_k;    // darkening per squared normalised radius
uniform vec4 u_render_camera;  // fx, fy, cx + 0.5, cy + 0.5 of the framebuffer (GL pixels)
uniform float u_alpha;         // the output's alpha: 1, or the surface's code in the ground pass

vec3 Sky(vec3 d) {
  float el = d.z;
  float t = pow(clamp(el, 0.0, 1.0), 0.45);
  vec3 c = mix(u_sky_horizon, u_sky_zenith, t);
  if (el < 0.0) c = u_sky_horizon * mix(1.0, 0.7, clamp(-el * 8.0, 0.0, 1.0));
  float mu = max(dot(d, u_sun_dir), 0.0);
  c += u_sun_radiance * (0.06 * pow(mu, 12.0) + 0.03 * pow(mu, 3.0));
  c += u_sun_radiance * u_sun_disc * smoothstep(0.99985, 0.99995, mu) * 40.0;
  return c;
}

// The colour of the haze along direction d: the horizon sky, brighter towards the sun.
vec3 FogColour(vec3 d) {
  float mu = max(dot(normalize(vec3(d.xy, 0.0) + vec3(0.0, 0.0, 1e-4)), u_sun_dir), 0.0);
  return u_sky_horizon + u_sun_radiance * (0.05 * mu * mu * mu);
}

vec4 Finish(vec3 radiance) {
  vec2 n = (gl_FragCoord.xy - u_render_camera.zw) / u_render_camera.xy;
  float vig = max(0.0, 1.0 - u_vignette_k * dot(n, n));
  vec3 x = radiance * u_exposure * vig;
  vec3 mapped = vec3(1.0) - exp(-x);  // simple filmic shoulder
  return vec4(pow(mapped, vec3(1.0 / 2.2)), u_alpha);
}

uint HashU(uvec2 q) {
  q = q * uvec2(1597334673u, 3812015801u);
  uint n = (q.x ^ q.y) * 1597334673u;
  n ^= n >> 16;
  return n * 2246822519u;
}
float Hash(vec2 cell) { return float(HashU(uvec2(ivec2(cell) + 65536))) * (1.0 / 4294967296.0); }
float ValueNoise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  vec2 u = f * f * (3.0 - 2.0 * f);
  float a = Hash(i), b = Hash(i + vec2(1, 0)), c = Hash(i + vec2(0, 1)), e = Hash(i + vec2(1, 1));
  return mix(mix(a, b, u.x), mix(c, e, u.x), u.y);
}
// Value noise at frequency `freq` (1/metres), faded to its mean where its cells shrink below a
// pixel (the procedural textures' anti-aliasing).
// g_footprint: metres per pixel at the fragment, set in main() (derivatives need uniform flow).
float g_footprint = 0.0;
float Noise(vec2 p, float freq) {
  float cells_per_pixel = g_footprint * freq;
  float fade = 1.0 - smoothstep(0.3, 0.8, cells_per_pixel);
  return fade > 0.0 ? mix(0.5, ValueNoise(p * freq), fade) : 0.5;
}
)";

inline constexpr const char* kSceneFragmentMain = R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_colour;
in vec2 v_uv;
flat in int v_material;
flat in uint v_id;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out uint o_id;  // the instance id, when the pass draws both at once

uniform int u_shadow;
uniform float u_shadow_alpha;
uniform float u_lamps;  // emitted radiance of vehicle lights
uniform vec3 u_head_pos;     // the ego's headlights (world, metres)
uniform vec3 u_head_dir;     // unit, horizontal, the ego's heading
uniform float u_head_power;  // 0: off; 1: a car's low beams
// Cross-section, absolute lateral offsets [forward, backward], metres.
uniform vec2 u_lanes_inner;
uniform vec2 u_lanes_outer;
uniform vec2 u_shoulder_outer;
uniform float u_median_half;
uniform int u_lanes;
uniform float u_wetness;  // RenderOptions::road_wetness (the programs built with WET_ROAD)

// Fraction of [x - w/2, x + w/2] inside [x0, x1] (a box-filtered edge).
float Band(float x, float x0, float x1, float w) {
  w = max(w, 1e-4);
  return clamp((min(x1, x + 0.5 * w) - max(x0, x - 0.5 * w)) / w, 0.0, 1.0);
}
// The 6 m dash / 12 m gap pattern along s, box-filtered over ws.
float DashIntegral(float s) { return floor(s / 18.0) * 6.0 + min(mod(s, 18.0), 6.0); }
float Dash(float s, float ws) {
  ws = max(ws, 1e-3);
  return clamp((DashIntegral(s + 0.5 * ws) - DashIntegral(s - 0.5 * ws)) / ws, 0.0, 1.0);
}

vec3 Grass(vec2 p) {
  float n = 0.65 * Noise(p, 0.7) + 0.35 * Noise(p, 3.1);
  return mix(vec3(0.045, 0.085, 0.025), vec3(0.09, 0.13, 0.04), n);
}

// The grass and the gravel strip beyond the paved edge (a: the absolute lateral offset, metres).
vec3 VergeAlbedo(vec2 p, float a, int side) {
  vec3 g = Grass(p);
  float edge = a < u_median_half ? u_median_half - a : a - u_shoulder_outer[side];
  return mix(vec3(0.11, 0.1, 0.09), g, smoothstep(0.15, 0.5, edge));
}

// Asphalt: fine grain, slab-scale blotches, darker wheel tracks, repair patches.
vec3 AsphaltAlbedo(float s, float a, int side, vec2 p, float wl, float ws, out float grain) {
  float inner = u_lanes_inner[side], outer = u_lanes_outer[side];
  grain = Noise(p, 9.0);
  float blotch = Noise(p, 0.35);
  float base = 0.075 + 0.014 * (grain - 0.5) + 0.022 * (blotch - 0.5);
  if (a > outer) base += 0.012;  // the hard shoulder is driven less
  float lane_w = (outer - inner) / float(u_lanes);
  if (a > inner && a < outer) {
    float q = mod(a - inner, lane_w) - 0.5 * lane_w;
    float aq = abs(q);
    float track = smoothstep(0.3, 0.75, aq) * (1.0 - smoothstep(1.05, 1.5, aq));
    base -= 0.009 * track;
    float cell = floor(s / 37.0);
    float lane = floor((a - inner) / lane_w);
    float h = Hash(vec2(cell, lane + 8.0 * float(side)));
    if (h < 0.12) {
      float s0 = cell * 37.0 + 5.0 + 20.0 * Hash(vec2(cell, lane + 31.0));
      base -= 0.02 * Band(s, s0, s0 + 6.0 + 10.0 * h, ws) * Band(abs(q), 0.0, 1.5, wl);
    }
  }
  return vec3(base) * vec3(1.0, 0.99, 0.97);
}

// The markings' cover (German rules): solid 0.30 m at both edges of the lanes, dashed 0.15 m
// lane lines.
float Markings(float s, float a, int side, float wl, float ws) {
  float inner = u_lanes_inner[side], outer = u_lanes_outer[side];
  float lane_w = (outer - inner) / float(u_lanes);
  float m = Band(a, inner - 0.30, inner, wl) + Band(a, outer, outer + 0.30, wl);
  float dash = Dash(s, ws);
  for (int k = 1; k < u_lanes; ++k) {
    float x = inner + float(k) * lane_w;
    m += Band(a, x - 0.075, x + 0.075, wl) * dash;
  }
  return clamp(m, 0.0, 1.0);
}

// `asphalt`: how much of the fragment is asphalt (not grass, gravel or paint): what rain wets.
vec3 RoadAlbedo(float s, float lat, vec2 p, float wl, float ws, out float asphalt) {
  asphalt = 0.0;
  float a = abs(lat);
  int side = lat < 0.0 ? 0 : 1;
  if (a < u_median_half || a > u_shoulder_outer[side]) return VergeAlbedo(p, a, side);
  float grain;
  vec3 albedo = AsphaltAlbedo(s, a, side, p, wl, ws, grain);
  asphalt = 1.0;
  float m = Markings(s, a, side, wl, ws);
  if (m <= 0.0) return albedo;
  asphalt = 1.0 - m;
  float wear = 0.8 + 0.2 * grain;
  return mix(albedo, vec3(0.62 * wear), m);
}

#if defined(GROUND_PER_PIXEL)
// Shaded once per output pixel, the road looks at the samples a supersampled pass would shade
// (SUBSAMPLES per side, each box-filtered as that pass filters it): the share of them on the
// verges, and the markings' mean cover m and mean m^2 over them. The pixel's colour is then the
// mean of the samples' tone-mapped colours, as that pass's box filter takes it, with a sample's
// colour as a function of its cover (concave: a half-covered sample is brighter than the mean of
// asphalt and paint) taken as the parabola through m = 0, 1/2 and 1: the markings' and the
// verges' edges come out as supersampled. SUBSAMPLES: defined with the program (a constant
// unrolls the loops).
vec3 VergeAndPaintCover() {
  vec2 dx = dFdx(v_uv), dy = dFdy(v_uv);
  const float n = float(SUBSAMPLES);
  float wl = fwidth(v_uv.y) * 1.2 / n, ws = fwidth(v_uv.x) * 1.2 / n;
  // Only the marking nearest the pixel's centre can reach its samples (lanes are metres wide).
  float a0 = abs(v_uv.y);
  int side0 = v_uv.y < 0.0 ? 0 : 1;
  float inner = u_lanes_inner[side0], outer = u_lanes_outer[side0];
  float lane_w = (outer - inner) / float(u_lanes);
  float k = clamp(floor((a0 - inner) / lane_w + 0.5), 0.0, float(u_lanes));
  float x = inner + k * lane_w;
  float x0 = k == 0.0 ? inner - 0.30 : (k == float(u_lanes) ? outer : x - 0.075);
  float x1 = k == 0.0 ? inner : (k == float(u_lanes) ? outer + 0.30 : x + 0.075);
  float dashed = k == 0.0 || k == float(u_lanes) ? 0.0 : 1.0;
  float verge = 0.0, paint = 0.0, paint2 = 0.0;
  for (int j = 0; j < SUBSAMPLES; ++j) {
    for (int i = 0; i < SUBSAMPLES; ++i) {
      vec2 o = (vec2(float(i), float(j)) + 0.5) / n - 0.5;
      vec2 uv = v_uv + dx * o.x + dy * o.y;
      float a = abs(uv.y);
      int side = uv.y < 0.0 ? 0 : 1;
      if (a < u_median_half || a > u_shoulder_outer[side]) {
        verge += 1.0;
      } else {
        float m = Band(a, x0, x1, wl) * mix(1.0, Dash(uv.x, ws), dashed);
        paint += m;
        paint2 += m * m;
      }
    }
  }
  return vec3(verge, paint, paint2) / (n * n);
}
#endif

vec3 TerrainAlbedo(vec2 p) {
  // A patchwork of fields, rotated against the road; meadows dominate.
  const float c = 0.94, s = 0.342;
  vec2 q = vec2(c * p.x - s * p.y, s * p.x + c * p.y);
  vec2 cell = floor(q / vec2(170.0, 110.0));
  float h = Hash(cell + vec2(11.0, 37.0));
  vec3 field;
  if (h < 0.5) field = vec3(0.05, 0.095, 0.028);
  else if (h < 0.68) field = vec3(0.035, 0.07, 0.022);
  else if (h < 0.84) field = vec3(0.14, 0.12, 0.05);
  else field = vec3(0.09, 0.065, 0.04);
  float n = Noise(p, 0.05) * 0.7 + Noise(p, 0.9) * 0.3;
  return field * (0.75 + 0.5 * n);
}

// Irradiance from the ego's low beams at this surface: a beam +-25 deg wide that ends sharply
// just below the lamps' horizon (a dipped beam's cut-off), falling off with the squared
// distance (softened near the lamps, whose light spreads over their lenses).
vec3 Headlights(vec3 n) {
  if (u_head_power <= 0.0) return vec3(0.0);
  vec3 l = u_head_pos - v_world;
  float d = length(l);
  vec3 to = -l / max(d, 1e-3);
  float along = dot(to, u_head_dir);
  float across = abs(to.x * u_head_dir.y - to.y * u_head_dir.x);
  float azimuth = atan(across, max(along, 1e-4));
  float elevation = asin(clamp(to.z, -1.0, 1.0));
  float beam = (1.0 - smoothstep(0.15, 0.65, azimuth)) *
               (1.0 - smoothstep(-0.02, 0.005, elevation)) * step(0.0, along);
  float ndl = max(dot(n, l / max(d, 1e-3)), 0.0);
  return vec3(1.0, 0.96, 0.88) * (4000.0 * u_head_power * beam * ndl / (d * d + 25.0));
}

// Sun, sky and (in the programs built with EGO_HEADLIGHTS: llvmpipe runs every branch, so what
// is off is compiled out) the ego's low beams.
vec3 Irradiance(vec3 n, float ndl, vec3 ambient) {
#if defined(EGO_HEADLIGHTS)
  return u_sun_radiance * ndl + ambient + Headlights(n);
#else
  return u_sun_radiance * ndl + ambient;
#endif
}

void main() {
  vec3 to_eye = u_camera_pos - v_world;
  float dist = length(to_eye);
  g_footprint = max(fwidth(v_world.x), fwidth(v_world.y));
  vec3 view = to_eye / max(dist, 1e-4);
  float transmittance = exp(-u_fog_extinction * dist);
#if defined(SHADOW_PASS)
  o_colour = vec4(0.0, 0.0, 0.0, u_shadow_alpha * transmittance);
#else
  vec3 n = normalize(v_normal);
  if (dot(n, view) < 0.0) n = -n;  // y is flipped (image rows top-down): no face culling
  float ndl = max(dot(n, u_sun_dir), 0.0);
  vec3 ambient = u_ambient * (0.7 + 0.3 * n.z);
#if defined(ROAD_PROGRAM) && defined(GROUND_PER_PIXEL)
  float a = abs(v_uv.y);
  int side = v_uv.y < 0.0 ? 0 : 1;
  float grain;
  vec3 albedo = AsphaltAlbedo(v_uv.x, a, side, v_world.xy, fwidth(v_uv.y), fwidth(v_uv.x), grain);
  vec3 irradiance = Irradiance(n, ndl, ambient);
#if defined(WET_ROAD)
  albedo *= 1.0 - 0.45 * u_wetness;
#endif
  vec3 radiance = albedo * irradiance;
#if defined(WET_ROAD)
  float cos_v = clamp(dot(n, view), 0.0, 1.0);
  float f = 0.02 + 0.98 * pow(1.0 - cos_v, 5.0);
  vec3 r = reflect(-view, n);
  radiance = mix(radiance, Sky(r), u_wetness * f);
#endif
  vec3 cover = VergeAndPaintCover();
  vec3 fog = FogColour(-view);
  vec3 verge = Finish(mix(fog, VergeAlbedo(v_world.xy, a, side) * irradiance, transmittance)).rgb;
  vec3 paint_radiance = vec3(0.62 * (0.8 + 0.2 * grain)) * irradiance;
  vec3 paint = Finish(mix(fog, paint_radiance, transmittance)).rgb;
  vec3 half_paint = Finish(mix(fog, 0.5 * (radiance + paint_radiance), transmittance)).rgb;
#elif defined(ROAD_PROGRAM)
  float paved;
  vec3 albedo =
      RoadAlbedo(v_uv.x, v_uv.y, v_world.xy, fwidth(v_uv.y) * 1.2, fwidth(v_uv.x) * 1.2, paved);
  // Wet asphalt: darker (the markings stay matt) and a mirror for the sky by Schlick's Fresnel
  // for water (f0 = 0.02).
#if defined(WET_ROAD)
  albedo *= 1.0 - 0.45 * u_wetness * paved;
#endif
  vec3 radiance = albedo * Irradiance(n, ndl, ambient);
#if defined(WET_ROAD)
  float cos_v = clamp(dot(n, view), 0.0, 1.0);
  float f = 0.02 + 0.98 * pow(1.0 - cos_v, 5.0);
  vec3 r = reflect(-view, n);
  radiance = mix(radiance, Sky(r), u_wetness * paved * f);
#endif
#elif defined(TERRAIN_PROGRAM)
  vec3 radiance = TerrainAlbedo(v_uv) * Irradiance(n, ndl, ambient);
#else
  // Objects: per material Fresnel at normal incidence, specular strength, gloss, reflection
  // scale, emission (lamps).
  int m = v_material;
  vec3 albedo = v_colour;
  float fresnel0 = m == 0 ? 0.03 : (m == 3 ? 0.08 : (m == 4 ? 0.04 : (m == 5 ? 0.1 : 0.0)));
  float spec = m == 0 ? 0.6 : (m == 3 ? 1.0 : (m == 4 ? 0.5 : (m == 5 ? 0.4 : 0.0)));
  float gloss = m == 3 ? 128.0 : (m == 0 ? 64.0 : 24.0);
  float reflect_scale = m == 0 ? 0.6 : 1.0;
  // Rear lights (red) glow far less than headlights.
  vec3 emission = m == 4 ? v_colour * u_lamps * (v_colour.g > 0.5 ? 1.0 : 0.12) : vec3(0.0);
  if (m == 4) albedo *= 0.5;
  if (m == 8) albedo *= 0.7 + 0.6 * Hash(floor(v_world.xy * 1.3 + v_world.z));
  vec3 radiance = albedo * Irradiance(n, ndl, ambient) + emission;
#if !defined(MATTE_OBJECTS)
  // (The program built with MATTE_OBJECTS draws only the materials without either: rubber,
  // concrete, foliage, matte, whose reflection weight and highlight are 0.)
  float cos_v = clamp(dot(n, view), 0.0, 1.0);
  float f = fresnel0 + (fresnel0 > 0.0 ? (1.0 - fresnel0) * pow(1.0 - cos_v, 5.0) : 0.0);
  vec3 r = reflect(-view, n);
  radiance = mix(radiance, Sky(r) * (r.z < 0.0 ? 0.3 : reflect_scale), f);
  vec3 h = normalize(u_sun_dir + view);
  radiance += u_sun_radiance * spec * pow(max(dot(n, h), 0.0), gloss) * ndl;
#endif
#endif
  radiance = mix(FogColour(-view), radiance, transmittance);
  o_colour = Finish(radiance);
#if defined(ROAD_PROGRAM) && defined(GROUND_PER_PIXEL)
  vec3 asphalt = o_colour.rgb;  // g(m) = asphalt + b m + c m^2 through g(1/2), g(1) = paint
  vec3 b = 4.0 * half_paint - 3.0 * asphalt - paint;
  vec3 c = 2.0 * (paint + asphalt) - 4.0 * half_paint;
  o_colour.rgb = verge * cover.x + asphalt * (1.0 - cover.x) + b * cover.y + c * cover.z;
#endif
  o_id = v_id;
#endif
}
)";

inline constexpr const char* kSkyVertex = R"(#version 330 core
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

inline constexpr const char* kSkyFragmentMain = R"(
uniform mat4 u_inv_view_proj;
uniform vec2 u_viewport;  // framebuffer size, pixels
layout(location = 0) out vec4 o_colour;
void main() {
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec4 p = u_inv_view_proj * vec4(ndc, 1.0, 1.0);  // a point on the near plane
  vec3 d = normalize(p.xyz / p.w - u_camera_pos);
  vec3 c = Sky(d);
  // Haze thickens towards the horizon (a 150 m deep hazy layer).
  float haze = exp(-u_fog_extinction * 150.0 / max(d.z + 0.01, 0.01));
  c = mix(FogColour(d), c, haze);
  o_colour = Finish(c);
}
)";

// Where the ground (road, terrain) was shaded once per output pixel beforehand: white, to be
// multiplied by the shadows, and the surface's code in alpha (renderer.cc, "ground per pixel";
// the sky's marker is the colour pass's clear colour).
inline constexpr const char* kGroundMarkerFragment = R"(#version 330 core
flat in uint v_id;
uniform float u_alpha;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out uint o_id;
void main() {
  o_colour = vec4(1.0, 1.0, 1.0, u_alpha);
  o_id = v_id;
}
)";

inline constexpr const char* kIdFragment = R"(#version 330 core
flat in uint v_id;
layout(location = 0) out uint o_id;
void main() { o_id = v_id; }
)";

}  // namespace radcam::render::shaders
