#pragma once

// Network inputs from a sample's buffers, shared by training and inference so both standardise
// the same way.

#include <torch/torch.h>

#include <cstring>
#include <opencv2/core.hpp>

#include "radcam/train/model.h"

namespace radcam::train {

// The layout of the image batch: channels-last on the fast paths, so the network reads it as
// it is written.
inline torch::Tensor EmptyImageBatch(long batch, int height, int width, bool channels_last) {
  return torch::empty({batch, 3, height, width}, torch::TensorOptions().memory_format(
                                                     channels_last ? at::MemoryFormat::ChannelsLast
                                                                   : at::MemoryFormat::Contiguous));
}

// image: CV_8UC3 BGR at the network size; radar: CV_32F inverse depth, same size. rgb is a
// 3 x H x W (any strides) and radar_out a contiguous 1 x H x W float tensor (e.g. one slot of a
// batch). Images stay uint8 in memory and are standardised here, through a table per channel.
inline void FillInputs(const cv::Mat& image, const cv::Mat& radar, const Normalisation& n,
                       torch::Tensor rgb, torch::Tensor radar_out) {
  const int H = radar.rows, W = radar.cols;
  float table[3][256];
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 256; ++i)
      table[c][i] = static_cast<float>((i / 255.0 - n.mean[c]) / n.stddev[c]);
  }
  auto a = rgb.accessor<float, 3>();
  for (int v = 0; v < H; ++v) {
    const cv::Vec3b* row = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < W; ++u) {
      for (int c = 0; c < 3; ++c) a[c][v][u] = table[c][row[u][c]];
    }
  }
  const cv::Mat scaled = radar * n.radar_scale;
  std::memcpy(radar_out.data_ptr<float>(), scaled.ptr<float>(), sizeof(float) * H * W);
}

}  // namespace radcam::train
