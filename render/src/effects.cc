#include "effects.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "radcam/core/target_clones.h"

namespace radcam::render {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The draws of pixels index .. index + n - 1, apart from their use so that the 64-bit
// multiplications vectorise (AVX2, AVX-512 where the CPU has it; the same numbers on every path).
RADCAM_CLONES void Draws(std::uint64_t key, std::uint64_t index, int n, std::uint64_t* out) {
  for (int u = 0; u < n; ++u) {
    out[u] = SplitMix64(key ^ ((index + static_cast<std::uint64_t>(u)) * 0xd1b54a32d192ed03ull));
  }
}

}  // namespace

void ApplyBlur(double sigma_px, cv::Mat* bgr) {
  if (!(sigma_px > 0)) return;
  cv::GaussianBlur(*bgr, *bgr, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REFLECT);
}

void ApplyNoise(double sigma, std::uint64_t seed, cv::Mat* bgr) {
  if (!(sigma > 0)) return;
  // One 64-bit draw per pixel; each channel sums four 5-bit uniforms (Irwin-Hall): the centred
  // sum has variance 4 (32^2 - 1) / 12 = 341, so it is scaled by sigma / sqrt(341) and rounded
  // (a table over its 125 values).
  const double scale = sigma / std::sqrt(341.0);
  int offset[125];
  for (int k = 0; k < 125; ++k) {
    offset[k] = static_cast<int>(std::lround(scale * (k - 62)));
  }
  const std::uint64_t key = SplitMix64(seed);
  const int channels = std::min(bgr->channels(), 3), step = bgr->channels();
  std::vector<std::uint64_t> draws(static_cast<std::size_t>(bgr->cols));
  std::uint64_t index = 0;
  for (int v = 0; v < bgr->rows; ++v, index += static_cast<std::uint64_t>(bgr->cols)) {
    Draws(key, index, bgr->cols, draws.data());
    unsigned char* row = bgr->ptr<unsigned char>(v);
    for (int u = 0; u < bgr->cols; ++u) {
      std::uint64_t r = draws[static_cast<std::size_t>(u)];
      for (int c = 0; c < channels; ++c) {
        const int sum =
            static_cast<int>((r & 31u) + ((r >> 5) & 31u) + ((r >> 10) & 31u) + ((r >> 15) & 31u));
        r >>= 20;
        unsigned char& x = row[u * step + c];
        x = cv::saturate_cast<unsigned char>(x + offset[sum]);
      }
    }
  }
}

}  // namespace radcam::render
