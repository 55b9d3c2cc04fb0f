#include "radcam/train/network.h"

#include "radcam/core/error.h"

namespace radcam::train {
namespace {

namespace nn = torch::nn;

// TF "same" padding of a stride-2 3x3 convolution is one extra row and column at the bottom
// right (for odd and even sizes alike here); Keras' MobileNet pads stride-2 depthwise blocks with
// ((0, 1), (0, 1)) and 'valid', which is the same.
void ConvBnRelu6(nn::Sequential& s, int in, int out, int kernel, int stride, int groups) {
  if (stride == 2) s->push_back(nn::ZeroPad2d(nn::ZeroPad2dOptions({0, 1, 0, 1})));
  s->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, kernel)
                              .stride(stride)
                              .padding(stride == 2 ? 0 : kernel / 2)
                              .groups(groups)
                              .bias(false)));
  s->push_back(nn::BatchNorm2d(nn::BatchNorm2dOptions(out).eps(1e-3).momentum(0.01)));
  s->push_back(nn::Hardtanh(nn::HardtanhOptions().min_val(0).max_val(6)));  // ReLU6
}

void ConvPrelu(nn::Sequential& s, int in, int out, int kernel) {
  s->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, kernel).padding(kernel / 2)));
  s->push_back(nn::PReLU(nn::PReLUOptions().num_parameters(out)));
}

void LinearPrelu(nn::Sequential& s, int in, int out) {
  s->push_back(nn::Linear(in, out));
  s->push_back(nn::PReLU(nn::PReLUOptions().num_parameters(out)));
}

int SameStride2(int n) { return (n + 1) / 2; }

}  // namespace

CalibNetImpl::CalibNetImpl(const NetworkOptions& o) : options_(o) {
  if (o.width_px < 8 || o.height_px < 8) {
    throw Error("network input must be at least 8x8 pixels, got " + std::to_string(o.width_px) +
                "x" + std::to_string(o.height_px));
  }
  if (!(o.dropout >= 0 && o.dropout < 1))
    throw Error("network.dropout must be in [0, 1), got " + std::to_string(o.dropout));
  nn::Sequential b;
  ConvBnRelu6(b, 3, 32, 3, 2, 1);       // conv1
  ConvBnRelu6(b, 32, 32, 3, 1, 32);     // conv_dw_1
  ConvBnRelu6(b, 32, 64, 1, 1, 1);      // conv_pw_1
  ConvBnRelu6(b, 64, 64, 3, 2, 64);     // conv_dw_2 (after conv_pad_2)
  ConvBnRelu6(b, 64, 128, 1, 1, 1);     // conv_pw_2
  ConvBnRelu6(b, 128, 128, 3, 1, 128);  // conv_dw_3 -> conv_dw_3_relu
  backbone = register_module("backbone", b);
  nn::Sequential m;
  ConvPrelu(m, 128, 16, 5);
  ConvPrelu(m, 16, 16, 1);
  ConvPrelu(m, 16, 16, 1);
  ConvPrelu(m, 16, 16, 5);
  ConvPrelu(m, 16, 16, 1);
  ConvPrelu(m, 16, 16, 1);
  mlpconv = register_module("mlpconv", m);
  // Keras pads the stride-2 depthwise conv with ((0, 1), (0, 1)) and uses 'valid': floor.
  const int h2 = (SameStride2(o.height_px) + 1 - 3) / 2 + 1,
            w2 = (SameStride2(o.width_px) + 1 - 3) / 2 + 1;
  nn::Sequential re;
  re->push_back(nn::Flatten());
  LinearPrelu(re, 16 * h2 * w2, 50);
  rgb_embedding = register_module("rgb_embedding", re);
  nn::Sequential ra;
  ra->push_back(nn::MaxPool2d(nn::MaxPool2dOptions(2)));
  ra->push_back(nn::Flatten());
  LinearPrelu(ra, (o.height_px / 2) * (o.width_px / 2), 50);
  radar_embedding = register_module("radar_embedding", ra);
  nn::Sequential hd;
  LinearPrelu(hd, 100, 512);
  hd->push_back(nn::Dropout(o.dropout));
  LinearPrelu(hd, 512, 256);
  hd->push_back(nn::Linear(256, 4));
  head = register_module("head", hd);
}

torch::Tensor CalibNetImpl::forward(const torch::Tensor& rgb, const torch::Tensor& radar) {
  const torch::Tensor a = rgb_embedding->forward(mlpconv->forward(backbone->forward(rgb)));
  const torch::Tensor b = radar_embedding->forward(radar);
  return head->forward(torch::cat({a, b}, 1));
}

void CalibNetImpl::Initialise(std::uint64_t seed) {
  torch::manual_seed(seed);
  torch::NoGradGuard no_grad;
  for (auto& m : modules(/*include_self=*/false)) {
    if (auto* conv = m->as<nn::Conv2d>()) {
      nn::init::orthogonal_(conv->weight);
      if (conv->bias.defined()) nn::init::zeros_(conv->bias);
    } else if (auto* linear = m->as<nn::Linear>()) {
      nn::init::orthogonal_(linear->weight);
      nn::init::zeros_(linear->bias);
    } else if (auto* prelu = m->as<nn::PReLU>()) {
      nn::init::constant_(prelu->weight, 0.25);
    }
  }
}

std::int64_t ParameterCount(const torch::nn::Module& module) {
  std::int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

torch::Tensor EuclideanLoss(const torch::Tensor& q_hat, const torch::Tensor& q) {
  return (q - q_hat).norm(2, {1}).mean();
}

torch::Tensor GeodesicLoss(const torch::Tensor& q_hat, const torch::Tensor& q, double alpha) {
  const torch::Tensor norm = q_hat.norm(2, {1});
  const torch::Tensor dot = (q * q_hat).sum(1) / norm;
  return (1 - dot.abs() + alpha * (1 - norm).abs()).mean();
}

void SaveBackbone(CalibNet& net, const std::string& path) {
  try {
    torch::serialize::OutputArchive archive;
    net->backbone->save(archive);
    archive.save_to(path);
  } catch (const c10::Error& e) {
    throw Error(path + ": cannot save the backbone: " + e.what_without_backtrace());
  }
}

void LoadBackbone(CalibNet& net, const std::string& path) {
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    net->backbone->load(archive);
  } catch (const c10::Error& e) {
    throw Error(path + ": not a radcam backbone file: " + e.what_without_backtrace());
  }
}

}  // namespace radcam::train
