#pragma once

// Network inputs from a sample's buffers, shared by training and inference so both standardise
// the same way.

#include <cstring>

#include <opencv2/core.hpp>
#include <torch/torch.h>

#include "radcam/train/model.h"

namespace radcam::train {

// The layout of the image batch: channels-last on the fast paths, so the network reads it as
// it is written.
inline torch::Tensor EmptyImageBatch(long batch, int height, int width, bool channels_last) {
  return torch::empty({batch, 3, height, width}, torch::TensorOptions().memory_format(
                                                     channels_last ? at::MemoryFormat::ChannelsLast
                                                                   : at::MemoryFormat::Contiguous));
}

// image: CV_8UC3 BGR at the network size; rgb a 3 x H x W float tensor (any strides, e.g. one
// slot of a batch). Images stay uint8 in memory and are standardised here, through a table per
// channel.
inline void FillImage(const cv::Mat& image, const Normalisation& n, torch::Tensor rgb) {
  float table[3][256];
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 256; ++i)
      table[c][i] = static_cast<float>((i / 255.0 - n.mean[c]) / n.stddev[c]);
  }
  auto a = rgb.accessor<float, 3>();
  for (int v = 0; v < image.rows; ++v) {
    const cv::Vec3b* row = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < image.cols; ++u) {
      for (int c = 0; c < 3; ++c) a[c][v][u] = table[c][row[u][c]];
    }
  }
}

// radar: CV_32F inverse depth at the network size, `projected` detections in it; radar_out a
// contiguous 1 x H x W float tensor.
inline void FillRadar(const cv::Mat& radar, int projected, const Normalisation& n,
                      torch::Tensor radar_out) {
  const cv::Mat scaled = radar * n.RadarFactor(projected);
  std::memcpy(radar_out.data_ptr<float>(), scaled.ptr<float>(),
              sizeof(float) * radar.rows * radar.cols);
}

inline void FillInputs(const cv::Mat& image, const cv::Mat& radar, int projected,
                       const Normalisation& n, torch::Tensor rgb, torch::Tensor radar_out) {
  FillImage(image, n, rgb);
  FillRadar(radar, projected, n, radar_out);
}

}  // namespace radcam::train
