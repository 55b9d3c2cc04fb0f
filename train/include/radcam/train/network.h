#pragma once

// The paper's two-stream network (docs/method.md, "Network"); coarse and fine stages are identical.
// Torch headers stay in train/ and eval/.

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "radcam/train/compute.h"
#include "radcam/train/network_options.h"

namespace radcam::train {

// A 3x3 depthwise convolution without bias: the function and weights (C x 1 x 3 x 3) of
// Conv2d(C, C, 3, groups = C). On the reference path it is nine shifted, per-channel weighted
// slices with a hand-written backward (libtorch's own CPU fallback runs grouped convolutions
// group by group); on the fast paths oneDNN's grouped convolution, 3x faster on NHWC.
class DepthwiseConv3x3Impl : public torch::nn::Module {
 public:
  DepthwiseConv3x3Impl(int channels, int stride, int padding);
  torch::Tensor forward(const torch::Tensor& x);
  void set_onednn(bool on) { onednn_ = on; }
  int stride() const { return stride_; }
  int padding() const { return padding_; }
  torch::Tensor weight;

 private:
  int stride_, padding_;
  bool onednn_ = false;
};
TORCH_MODULE(DepthwiseConv3x3);

// RGB stream: MobileNet v1 (width 1.0) up to conv_dw_3_relu (TF "same" padding, ReLU6, batch
// norm), then two MlpConv blocks (5x5, 1x1, 1x1 convolutions, 16 maps, PReLU after each).
// Radar stream: 2x2 max-pool. Each stream -> FC 50 + PReLU; concatenated -> FC 512 + PReLU ->
// dropout -> FC 256 + PReLU -> FC 4 (linear). PReLU has one slope per channel / feature.
class CalibNetImpl : public torch::nn::Module {
 public:
  explicit CalibNetImpl(const NetworkOptions& options = {});

  // rgb: N x 3 x H x W (standardised), radar: N x 1 x H x W (inverse depth). Returns N x 4, the
  // unnormalised quaternion (w, x, y, z) of the correction.
  torch::Tensor forward(const torch::Tensor& rgb, const torch::Tensor& radar);

  // The RGB stream's output (N x 16 x 37 x 60 at 240x150, flattened in C, H, W order), and the
  // rest of the network from it: forward(rgb, radar) = ForwardFromRgbFeatures(RgbFeatures(rgb),
  // radar). The features depend on the image alone, never on the decalibration, so a frozen RGB
  // stream's can be computed once per frame (TrainOptions::freeze_rgb_after_epochs).
  torch::Tensor RgbFeatures(const torch::Tensor& rgb);
  torch::Tensor ForwardFromRgbFeatures(const torch::Tensor& features, const torch::Tensor& radar);
  std::int64_t RgbFeatureSize() const { return rgb_feature_size_; }  // floats per sample

  // Orthogonal weights (the paper), zero biases, PReLU slopes 0.25, from an explicit seed.
  void Initialise(std::uint64_t seed);

  // Chooses the compute paths (compute.h); call again after loading a checkpoint, which brings
  // its own memory layout. Starts on the reference paths.
  void SetCompute(const ComputeOptions& compute);
  const ComputeOptions& compute() const { return compute_; }
  // Folds each batch norm into the convolution before it for evaluation-mode forwards on the
  // fast paths (weights W s, bias b - m s, s = gamma / sqrt(var + eps)); train() or SetCompute
  // drops the folded copy, so a net that trains again never runs stale weights.
  void FoldBatchNorm();
  void train(bool on = true) override;

  const NetworkOptions& options() const { return options_; }
  torch::nn::Sequential backbone{nullptr};  // the MobileNet part (loadable on its own)
  torch::nn::Sequential mlpconv{nullptr};
  torch::nn::Sequential rgb_embedding{nullptr}, radar_embedding{nullptr}, head{nullptr};

 private:
  struct FoldedConv {
    torch::Tensor weight, bias;
    int stride = 1, padding = 0, groups = 1;
    bool pad_bottom_right = false;  // TF "same" padding of the stride-2 layers
  };
  torch::Tensor Backbone(const torch::Tensor& x);
  NetworkOptions options_;
  std::int64_t rgb_feature_size_ = 0;
  ComputeOptions compute_{false, Precision::kFloat32};
  std::vector<FoldedConv> folded_;
};
TORCH_MODULE(CalibNet);

// clamp(batch_norm(x), 0, 6) for channels-last activations in one pass forward and two passes
// backward: separately, BatchNorm2d and Hardtanh read and write every activation of the
// MobileNet stream five times, through ATen kernels that are slow on NHWC, and once the
// convolutions ran on oneDNN they were most of a training step. x: N x C x H x W, float or
// bfloat16 (computed in float, returned in x's type, channels-last). Training mode: batch
// statistics, and bn's running statistics updated as BatchNorm2d updates them (momentum,
// unbiased running variance). Evaluation mode: the running statistics.
torch::Tensor BatchNormRelu6(const torch::Tensor& x, torch::nn::BatchNorm2dImpl& bn);

std::int64_t ParameterCount(const torch::nn::Module& module);

// Mean over the batch of ||W (q - q_hat)|| (the paper's loss with W = I), W = diag(1, tilt, pan,
// roll weights): for small angles a correction's x, y, z components are half its tilt, pan and
// roll (about camera x, y, z), so the weights say how much each axis's error counts.
torch::Tensor EuclideanLoss(const torch::Tensor& q_hat, const torch::Tensor& q,
                            const std::vector<double>& axis_weights = {1, 1, 1});
// Mean of 1 - |q . q_hat / ||q_hat||| + alpha |1 - ||q_hat|||.
torch::Tensor GeodesicLoss(const torch::Tensor& q_hat, const torch::Tensor& q,
                           double alpha = 0.005);

// Backbone weights from a file written by SaveBackbone (e.g. after synthetic pretraining, or
// converted from ImageNet weights elsewhere). Throws radcam::Error naming the file.
void SaveBackbone(CalibNet& net, const std::string& path);

// torch::load with a radcam::Error naming the file when it is corrupt or not a checkpoint. Any
// exception: on a malformed file libtorch's loader throws std::out_of_range, std::runtime_error
// and torch::jit::ErrorReport besides c10::Error (fuzz finding F5, docs/hardening.md).
[[noreturn]] void ThrowCheckpointError(const std::string& path, const std::exception& e);
// libtorch's loader can also crash on a malformed file (a SEGV in its TorchScript parser: fuzz
// finding F6, docs/hardening.md), which no handler catches: the file is first read by a forked
// child, and a child killed by a signal becomes a radcam::Error naming the file.
void CheckLoadableInAChild(const std::string& path);
template <class T>
void LoadCheckpoint(T& object, const std::string& path) {
  CheckLoadableInAChild(path);
  try {
    torch::load(object, path);
  } catch (const std::exception& e) {
    ThrowCheckpointError(path, e);
  }
}
void LoadBackbone(CalibNet& net, const std::string& path);

// Half-precision weights, how shipped models are stored (models/, docs/models.md): every
// floating-point parameter and buffer of `net` as float16, integer buffers as they are, by name.
// Loading converts them back to float32; a tensor missing from the file or of another shape
// than the network that train.yaml describes is an error naming the file and the tensor.
void SaveHalfPrecision(CalibNet& net, const std::string& path);
void LoadHalfPrecision(CalibNet& net, const std::string& path);
// A stage's weights either way: LoadHalfPrecision for a .f16.pt file, else LoadCheckpoint.
void LoadWeights(CalibNet& net, const std::string& path);

}  // namespace radcam::train
