#pragma once

// Network inputs from a sample's buffers, shared by training and inference so both standardise
// the same way.

#include <torch/torch.h>

#include <cstring>
#include <opencv2/core.hpp>

#include "radcam/train/model.h"

namespace radcam::train {

// image: CV_8UC3 BGR at the network size; radar: CV_32F inverse depth, same size. rgb is a
// 3 x H x W and radar_out a 1 x H x W float tensor (e.g. one slot of a batch).
inline void FillInputs(const cv::Mat& image, const cv::Mat& radar, const Normalisation& n,
                       torch::Tensor rgb, torch::Tensor radar_out) {
  const int H = radar.rows, W = radar.cols;
  auto a = rgb.accessor<float, 3>();
  for (int v = 0; v < H; ++v) {
    const cv::Vec3b* row = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < W; ++u) {
      for (int c = 0; c < 3; ++c)
        a[c][v][u] = static_cast<float>((row[u][c] / 255.0 - n.mean[c]) / n.stddev[c]);
    }
  }
  const cv::Mat scaled = radar * n.radar_scale;
  std::memcpy(radar_out.data_ptr<float>(), scaled.ptr<float>(), sizeof(float) * H * W);
}

}  // namespace radcam::train
