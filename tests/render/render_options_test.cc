#include "radcam/render/render_options.h"

#include <cmath>

#include <gtest/gtest.h>

#include "radcam/core/error.h"

namespace radcam::render {
namespace {

std::string Why(const RenderOptions& o) {
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  return why;
}

GTEST_TEST(RenderOptions, DefaultsAndPresetsAreValid) {
  std::string why;
  EXPECT_TRUE(RenderOptions{}.IsValid(&why)) << why;
  for (int p = 0; p < kNumPresets; ++p) {
    EXPECT_TRUE(WithPreset(RenderOptions{}, static_cast<Preset>(p)).IsValid(&why)) << why;
  }
  EXPECT_EQ(ToString(Preset::kNight), "night");
}

GTEST_TEST(RenderOptions, MessagesNameFieldAndValue) {
  RenderOptions o;
  o.samples = 0;
  EXPECT_EQ(Why(o), "render.samples must be in [1, 16], got 0");
  EXPECT_THROW(o.Validate(), Error);
  o = RenderOptions{};
  o.supersampling = 5;
  EXPECT_EQ(Why(o), "render.supersampling must be in [1, 4], got 5");
  o = RenderOptions{};
  o.time_of_day_h = 24.0;
  EXPECT_EQ(Why(o), "render.time_of_day_h must be in [0, 24) hours, got 24");
  o = RenderOptions{};
  o.fog_visibility_m = 0.0;
  EXPECT_EQ(Why(o), "render.fog_visibility_m must be > 0 metres, got 0");
  o = RenderOptions{};
  o.effects.noise_sigma = -1;
  EXPECT_EQ(Why(o), "render.noise_sigma must be in [0, 50] grey levels, got -1");
  o = RenderOptions{};
  o.effects.blur_px = 25;
  EXPECT_EQ(Why(o), "render.blur_px must be in [0, 20] pixels, got 25");
  o = RenderOptions{};
  o.overcast = 1.5;
  EXPECT_EQ(Why(o), "render.overcast must be in [0, 1], got 1.5");
  o = RenderOptions{};
  o.day_of_year = 0;
  EXPECT_EQ(Why(o), "render.day_of_year must be in [1, 366], got 0");
  o = RenderOptions{};
  o.gl_major_version = 2;
  o.gl_minor_version = 0;
  EXPECT_EQ(Why(o), "render.gl_major_version.gl_minor_version must be at least 3.3, got 2.0");
  o = RenderOptions{};
  o.gantry_stations_m = {1.0, std::nan("")};
  EXPECT_EQ(Why(o), "render.gantry_stations_m[1] must be finite, got nan");
}

GTEST_TEST(RenderOptions, RandomizedIsValidAndSeeded) {
  const RenderOptions base;
  int night = 0, fog = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const RenderOptions o = Randomized(base, seed);
    std::string why;
    ASSERT_TRUE(o.IsValid(&why)) << "seed " << seed << ": " << why;
    night += o.time_of_day_h > 21.0 || o.time_of_day_h < 5.0;
    fog += o.fog_visibility_m < 400;
  }
  EXPECT_GT(night, 5);
  EXPECT_GT(fog, 5);
  const RenderOptions a = Randomized(base, 9), b = Randomized(base, 9), c = Randomized(base, 10);
  EXPECT_EQ(a.time_of_day_h, b.time_of_day_h);
  EXPECT_EQ(a.effects.noise_sigma, b.effects.noise_sigma);
  EXPECT_NE(a.effects.noise_sigma, c.effects.noise_sigma);
}

}  // namespace
}  // namespace radcam::render
