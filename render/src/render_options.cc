#include "radcam/render/render_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/random.h"

namespace radcam::render {
namespace {}  // namespace

std::string_view ToString(Preset p) {
  switch (p) {
    case Preset::kDay:
      return "day";
    case Preset::kOvercast:
      return "overcast";
    case Preset::kHaze:
      return "haze";
    case Preset::kFog:
      return "fog";
    case Preset::kDusk:
      return "dusk";
    case Preset::kNight:
      return "night";
  }
  return "?";
}

bool RenderOptions::IsValid(std::string* why) const {
  const Validator v("render.");
  Validate(v);
  return v.Report(why);
}

void RenderOptions::Validate(const Validator& v) const {
  auto in_range = [](double x, double lo, double hi) {
    return std::isfinite(x) && x >= lo && x <= hi;
  };
  if (samples < 1 || samples > 16) {
    return v.Fail("samples", " must be in [1, 16], got " + std::to_string(samples));
  }
  if (supersampling < 1 || supersampling > 4) {
    return v.Fail("supersampling", " must be in [1, 4], got " + std::to_string(supersampling));
  }
  if (!std::isfinite(time_of_day_h) || time_of_day_h < 0 || time_of_day_h >= 24) {
    return v.Fail("time_of_day_h", " must be in [0, 24) hours, got " + FormatNumber(time_of_day_h));
  }
  if (day_of_year < 1 || day_of_year > 366) {
    return v.Fail("day_of_year", " must be in [1, 366], got " + std::to_string(day_of_year));
  }
  if (!in_range(latitude_deg, -90, 90)) {
    return v.Fail("latitude_deg",
                  " must be in [-90, 90] degrees, got " + FormatNumber(latitude_deg));
  }
  if (!in_range(overcast, 0, 1)) {
    return v.Fail("overcast", " must be in [0, 1], got " + FormatNumber(overcast));
  }
  if (!in_range(road_wetness, 0, 1)) {
    return v.Fail("road_wetness", " must be in [0, 1], got " + FormatNumber(road_wetness));
  }
  if (!std::isfinite(fog_visibility_m) || !(fog_visibility_m > 0)) {
    return v.Fail("fog_visibility_m", " must be > 0 metres, got " + FormatNumber(fog_visibility_m));
  }
  effects.Validate(v);
  if (!std::isfinite(ego_headlights) || ego_headlights > 100) {
    return v.Fail("ego_headlights", " must be finite and <= 100 (negative = automatic), got " +
                                        FormatNumber(ego_headlights));
  }
  if (!std::isfinite(vehicle_lights) || vehicle_lights > 100) {
    return v.Fail("vehicle_lights", " must be finite and <= 100 (negative = automatic), got " +
                                        FormatNumber(vehicle_lights));
  }
  for (std::size_t i = 0; i < gantry_stations_m.size(); ++i) {
    if (!std::isfinite(gantry_stations_m[i])) {
      return v.Fail("gantry_stations_m[" + std::to_string(i) + "]",
                    " must be finite, got " + FormatNumber(gantry_stations_m[i]));
    }
  }
  for (std::size_t i = 0; i < vehicle_meshes.size(); ++i) {
    if (vehicle_meshes[i].path.empty()) {
      return v.Fail("vehicle_meshes[" + std::to_string(i) + "].path", " must not be empty");
    }
  }
  if (gl_major_version < 3 || (gl_major_version == 3 && gl_minor_version < 3) ||
      gl_minor_version < 0) {
    return v.Fail("gl_major_version.gl_minor_version", " must be at least 3.3, got " +
                                                           std::to_string(gl_major_version) + "." +
                                                           std::to_string(gl_minor_version));
  }
}

void RenderOptions::Validate() const {
  std::string why;
  if (!IsValid(&why)) throw Error(why);
}

RenderOptions WithPreset(RenderOptions o, Preset preset) {
  // time of day (hours), cloud cover, meteorological visibility (metres), exposure (EV)
  static constexpr struct {
    Preset preset;
    double time_of_day_h, overcast, fog_visibility_m, exposure_ev;
  } kPresets[] = {
      {Preset::kDay, 11.0, 0.0, 8000.0, 0.0},  {Preset::kOvercast, 13.0, 1.0, 2500.0, 0.5},
      {Preset::kHaze, 10.0, 0.3, 1000.0, 0.0}, {Preset::kFog, 9.0, 1.0, 200.0, 0.5},
      {Preset::kDusk, 19.6, 0.1, 6000.0, 1.0}, {Preset::kNight, 23.0, 0.0, 5000.0, 2.0}};
  for (const auto& p : kPresets) {
    if (p.preset != preset) continue;
    o.time_of_day_h = p.time_of_day_h;
    o.overcast = p.overcast;
    o.fog_visibility_m = p.fog_visibility_m;
    o.effects.exposure_ev = p.exposure_ev;
  }
  return o;
}

RenderOptions Randomized(const RenderOptions& base, std::uint64_t seed) {
  Rng rng(seed);
  // Mostly daylight, as in the recorded data: 45 % clear day, 37 % overcast, haze or fog, 18 %
  // dusk or night.
  const double p = rng.Uniform01();
  Preset preset = Preset::kDay;
  if (p < 0.45) {
    preset = Preset::kDay;
  } else if (p < 0.60) {
    preset = Preset::kOvercast;
  } else if (p < 0.75) {
    preset = Preset::kHaze;
  } else if (p < 0.82) {
    preset = Preset::kFog;
  } else if (p < 0.92) {
    preset = Preset::kDusk;
  } else {
    preset = Preset::kNight;
  }
  RenderOptions o = WithPreset(base, preset);
  // Times relative to sunrise and sunset of the drawn day (solar time, hours).
  o.day_of_year = 1 + static_cast<int>(rng.Uniform(0, 365));
  const double kDeg = M_PI / 180.0;
  const double decl = -23.44 * kDeg * std::cos(2 * M_PI * (o.day_of_year + 10) / 365.0);
  const double cos_h0 = -std::tan(o.latitude_deg * kDeg) * std::tan(decl);
  const double h0 = std::acos(std::clamp(cos_h0, -1.0, 1.0)) / kDeg / 15.0;  // half day, hours
  const double sunrise = 12.0 - h0, sunset = 12.0 + h0;
  if (preset == Preset::kDusk) {
    o.time_of_day_h = sunset + rng.Uniform(-0.7, 0.3);
  } else if (preset == Preset::kNight) {
    o.time_of_day_h = sunset + 1.5 < 23.5 ? rng.Uniform(sunset + 1.5, 23.9)
                                          : rng.Uniform(0.0, std::max(0.1, sunrise - 1.5));
  } else {
    o.time_of_day_h = rng.Uniform(std::min(sunrise + 1.0, 11.0), std::max(sunset - 1.0, 13.0));
  }
  o.time_of_day_h = std::clamp(o.time_of_day_h, 0.0, 23.99);
  o.fog_visibility_m *= std::exp(rng.Uniform(-0.4, 0.4));
  o.effects.exposure_ev += rng.Uniform(-0.7, 0.7);
  o.effects.noise_sigma = rng.Uniform(0.5, 4.0);
  o.effects.blur_px = rng.Uniform01() < 0.3 ? rng.Uniform(0.3, 1.2) : 0.0;
  o.effects.vignetting = rng.Uniform(0.05, 0.3);
  return o;
}

}  // namespace radcam::render
