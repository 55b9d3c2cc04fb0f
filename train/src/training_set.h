#pragma once

// The training and validation sets as the trainer holds them: every frame loaded once at the
// network's size, and the decalibrated samples drawn from them, each from its own seed (so the
// sets do not depend on the thread count, and a resumed run draws what an uninterrupted one did).

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <torch/torch.h>

#include "radcam/core/camera.h"
#include "radcam/train/model.h"
#include "radcam/train/trainer.h"

namespace radcam::train {

struct Frame {
  cv::Mat image;       // network size, CV_8UC3 BGR
  CameraModel camera;  // as stored
  Eigen::Isometry3d H_gt;
  std::vector<Eigen::Vector3d> points;
};

// A radar image kept sparse: a few dozen detections, not the 36,000 pixels of a dense image
// (dense, the 30,000 samples of one epoch were 4.3 GB, allocated anew every epoch).
struct SparseRadar {
  int width = 0, height = 0;
  std::vector<std::pair<int, float>> cells;  // (v * width + u, inverse depth) of nonzero pixels

  static SparseRadar From(const cv::Mat& dense) {
    SparseRadar r;
    r.width = dense.cols;
    r.height = dense.rows;
    for (int v = 0; v < dense.rows; ++v) {
      const float* row = dense.ptr<float>(v);
      for (int u = 0; u < dense.cols; ++u) {
        if (row[u] != 0) r.cells.emplace_back(v * dense.cols + u, row[u]);
      }
    }
    return r;
  }
  // The dense image times `scale` into a contiguous 1 x H x W float tensor.
  void Fill(double scale, torch::Tensor out) const {
    float* data = out.data_ptr<float>();
    std::fill(data, data + static_cast<std::size_t>(width) * height, 0.0f);
    for (const auto& [index, value] : cells) data[index] = static_cast<float>(value * scale);
  }
};

struct Item {
  int frame = 0;
  SparseRadar radar;    // network size, inverse depth
  Eigen::Isometry3d H;  // the extrinsic the radar image was projected with
  Eigen::Quaterniond label;
  int projected = 0;  // detections in the image (the paper's filter counts them)
  // The frame's detections this sample keeps (TrainOptions::detection_dropout), in order; empty:
  // all of them.
  std::vector<int> kept;
};

const std::vector<Eigen::Vector3d>& PointsOf(const Frame& f, const Item& it,
                                             std::vector<Eigen::Vector3d>* storage);

// Every frame's camera turned by U(+-turn_deg) (TrainOptions::camera_turn_deg), or left as it
// is when they are all 0.
struct CameraTurns {
  std::vector<double> turn_deg = {0, 0, 0};
  std::uint64_t seed = 0;
  bool any() const { return turn_deg[0] > 0 || turn_deg[1] > 0 || turn_deg[2] > 0; }
};

// Loads every frame of the datasets, in parallel, images resized once to the network size.
std::vector<Frame> LoadFrames(const std::vector<std::string>& folders, const SampleOptions& so,
                              int threads, const std::function<void(const std::string&)>& log,
                              const CameraTurns& turns = {});

// The dataset D: samples_per_frame decalibrated samples per frame, each from its own seed, so the
// result does not depend on the thread count. `dropout`: TrainOptions::detection_dropout, drawn
// per sample from its own seed under `seed`.
std::vector<Item> BuildItems(const std::vector<Frame>& frames, const TrainOptions& o,
                             std::uint64_t seed, const std::string& what, double dropout = 0);

// The samples' mean count of detections in the image.
double MeanProjected(const std::vector<Item>& items);

// `per_detection`: TrainOptions::radar_per_detection, the reference the training samples' mean
// count of detections in the image.
Normalisation ComputeNormalisation(const std::vector<Frame>& frames, const std::vector<Item>& items,
                                   bool per_detection);
// The share of `frames` whose detections are all flat (core/flat_radar.h: AllFlat), 0-1.
double FlatRadarShare(const std::vector<Frame>& frames);

// Epoch e's order of the training samples, from its own seed (a resumed run sees the same).
std::vector<int> ShuffledOrder(std::size_t n, std::uint64_t seed, int epoch);

}  // namespace radcam::train
