#include "ground_composite.h"

#include <cstdint>
#include <cstring>

#include "radcam/core/error.h"

namespace radcam::render {
namespace {

int Sign(int x) { return (x > 0) - (x < 0); }

}  // namespace

cv::Mat CompositeGround(const cv::Mat& samples, const cv::Mat& ground, int ss) {
  if (samples.type() != CV_8UC4 || ground.type() != CV_8UC4 || ss < 1 ||
      samples.cols != ss * ground.cols || samples.rows != ss * ground.rows) {
    throw Error("render: CompositeGround needs RGBA samples of ss x the ground's size");
  }
  const int W = ground.cols, H = ground.rows, n = ss * ss;
  const std::uint32_t half = 255u * static_cast<std::uint32_t>(n) / 2;
  const std::uint32_t denominator = 255u * static_cast<std::uint32_t>(n);
  cv::Mat out(H, W, CV_8UC3);
  // The colour of ground surface `code` for a sample of pixel (u, v) offset by (dx, dy) samples.
  auto ground_for = [&](int u, int v, int dx, int dy, std::uint8_t code) -> const std::uint8_t* {
    const std::uint8_t* here = ground.ptr<std::uint8_t>(v) + 4 * u;
    if (here[3] == code) return here;
    const int sx = Sign(dx), sy = Sign(dy);
    const int toward[3][2] = {{sx, sy}, {sx, 0}, {0, sy}};
    for (const auto& o : toward) {
      const int x = u + o[0], y = v + o[1];
      if ((o[0] == 0 && o[1] == 0) || x < 0 || y < 0 || x >= W || y >= H) continue;
      const std::uint8_t* p = ground.ptr<std::uint8_t>(y) + 4 * x;
      if (p[3] == code) return p;
    }
    for (int oy = -1; oy <= 1; ++oy) {
      for (int ox = -1; ox <= 1; ++ox) {
        const int x = u + ox, y = v + oy;
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        const std::uint8_t* p = ground.ptr<std::uint8_t>(y) + 4 * x;
        if (p[3] == code) return p;
      }
    }
    return here;  // no neighbour shows it (a sliver): the pixel's own ground
  };
  const int mid2 = ss - 1;  // twice the block's centre, in samples
  for (int v = 0; v < H; ++v) {
    const std::uint8_t* g_row = ground.ptr<std::uint8_t>(v);
    auto* o = out.ptr<std::uint8_t>(v);
    for (int u = 0; u < W; ++u) {
      const std::uint8_t* g = g_row + 4 * u;
      // The common case: every sample unshadowed ground of the pixel's own surface (white, its
      // code in alpha: one 32-bit word, byte order aside).
      std::uint32_t marker;
      const std::uint8_t white[4] = {255, 255, 255, g[3]};
      std::memcpy(&marker, white, 4);
      bool plain = true;
      for (int j = 0; j < ss && plain; ++j) {
        const std::uint8_t* s = samples.ptr<std::uint8_t>(v * ss + j) + 4 * u * ss;
        for (int i = 0; i < ss; ++i) {
          std::uint32_t word;
          std::memcpy(&word, s + 4 * i, 4);
          plain &= word == marker;
        }
      }
      if (plain) {
        o[3 * u] = g[2], o[3 * u + 1] = g[1], o[3 * u + 2] = g[0];
        continue;
      }
      std::uint32_t sum[3] = {0, 0, 0};
      for (int j = 0; j < ss; ++j) {
        const std::uint8_t* s = samples.ptr<std::uint8_t>(v * ss + j) + 4 * u * ss;
        for (int i = 0; i < ss; ++i, s += 4) {
          if (s[3] == 255) {
            for (int c = 0; c < 3; ++c) sum[c] += 255u * s[c];
          } else {
            const std::uint8_t* c_ground = ground_for(u, v, 2 * i - mid2, 2 * j - mid2, s[3]);
            for (int c = 0; c < 3; ++c) sum[c] += static_cast<std::uint32_t>(c_ground[c]) * s[c];
          }
        }
      }
      for (int c = 0; c < 3; ++c) {
        o[3 * u + 2 - c] = static_cast<std::uint8_t>((sum[c] + half) / denominator);
      }
    }
  }
  return out;
}

}  // namespace radcam::render
