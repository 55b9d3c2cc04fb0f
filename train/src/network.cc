#include "radcam/train/network.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <ATen/autocast_mode.h>

#include "radcam/core/error.h"
#include "weights_archive.h"

namespace radcam::train {
namespace {

namespace nn = torch::nn;

// TF "same" padding of a stride-2 3x3 convolution is one extra row and column at the bottom
// right (for odd and even sizes alike here); Keras' MobileNet pads stride-2 depthwise blocks with
// ((0, 1), (0, 1)) and 'valid', which is the same.
void ConvBnRelu6(nn::Sequential& s, int in, int out, int kernel, int stride, int groups) {
  if (stride == 2) s->push_back(nn::ZeroPad2d(nn::ZeroPad2dOptions({0, 1, 0, 1})));
  if (groups > 1 && groups == in && in == out && kernel == 3) {
    s->push_back(DepthwiseConv3x3(in, stride, stride == 2 ? 0 : 1));
  } else {
    s->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, kernel)
                                .stride(stride)
                                .padding(stride == 2 ? 0 : kernel / 2)
                                .groups(groups)
                                .bias(false)));
  }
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

// The slice of a padded input that kernel tap (i, j) sees, for an output of h x w.
torch::Tensor Tap(const torch::Tensor& x, int i, int j, int64_t stride, int64_t h, int64_t w) {
  return x.slice(2, i, i + stride * (h - 1) + 1, stride)
      .slice(3, j, j + stride * (w - 1) + 1, stride);
}

struct DepthwiseFunction : public torch::autograd::Function<DepthwiseFunction> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, int64_t stride) {
    const int64_t h = (x.size(2) - 3) / stride + 1, w = (x.size(3) - 3) / stride + 1;
    const int64_t c = x.size(1);
    torch::Tensor y = torch::zeros({x.size(0), c, h, w}, x.options());
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        y.addcmul_(Tap(x, i, j, stride, h, w), weight.select(2, i).select(2, j).view({1, c, 1, 1}));
      }
    }
    ctx->save_for_backward({x, weight});
    ctx->saved_data["stride"] = stride;
    return y;
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &x = saved[0], &weight = saved[1];
    const int64_t stride = ctx->saved_data["stride"].toInt();
    const torch::Tensor g = grads[0].contiguous();
    const int64_t h = g.size(2), w = g.size(3), c = x.size(1);
    torch::Tensor gx = torch::zeros_like(x), gw = torch::zeros_like(weight);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        Tap(gx, i, j, stride, h, w)
            .addcmul_(g, weight.select(2, i).select(2, j).view({1, c, 1, 1}));
        gw.select(2, i).select(2, j).view({c}).copy_(
            (g * Tap(x, i, j, stride, h, w)).sum({0, 2, 3}));
      }
    }
    return {gx, gw, torch::Tensor()};
  }
};

// CPU autocast to bf16 for a scope, restoring what was set before; the outermost scope clears
// the cast weights it cached (they go stale at the next optimiser step).
class AutocastBf16 {
 public:
  explicit AutocastBf16(bool on) : on_(on) {
    if (!on_) return;
    was_enabled_ = at::autocast::is_cpu_enabled();
    was_dtype_ = at::autocast::get_autocast_cpu_dtype();
    at::autocast::set_cpu_enabled(true);
    at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
    at::autocast::increment_nesting();
  }
  ~AutocastBf16() {
    if (!on_) return;
    if (at::autocast::decrement_nesting() == 0) at::autocast::clear_cache();
    at::autocast::set_cpu_enabled(was_enabled_);
    at::autocast::set_autocast_cpu_dtype(was_dtype_);
  }
  AutocastBf16(const AutocastBf16&) = delete;
  AutocastBf16& operator=(const AutocastBf16&) = delete;

 private:
  bool on_, was_enabled_ = false;
  at::ScalarType was_dtype_ = at::kBFloat16;
};

}  // namespace

DepthwiseConv3x3Impl::DepthwiseConv3x3Impl(int channels, int stride, int padding)
    : stride_(stride), padding_(padding) {
  weight = register_parameter("weight", torch::empty({channels, 1, 3, 3}));
  nn::init::kaiming_uniform_(weight, std::sqrt(5.0));
}

torch::Tensor DepthwiseConv3x3Impl::forward(const torch::Tensor& input) {
  namespace F = torch::nn::functional;
  if (onednn_) return torch::conv2d(input, weight, {}, stride_, padding_, 1, weight.size(0));
  const torch::Tensor x =
      padding_ > 0 ? F::pad(input, F::PadFuncOptions({padding_, padding_, padding_, padding_}))
                   : input;
  return DepthwiseFunction::apply(x, weight, static_cast<int64_t>(stride_));
}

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
  rgb_feature_size_ = 16 * h2 * w2;
  nn::Sequential re;
  re->push_back(nn::Flatten());
  LinearPrelu(re, static_cast<int>(rgb_feature_size_), 50);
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
  return ForwardFromRgbFeatures(RgbFeatures(rgb), radar);
}

torch::Tensor CalibNetImpl::RgbFeatures(const torch::Tensor& rgb) {
  if (!compute_.fast_paths) return mlpconv->forward(backbone->forward(rgb)).flatten(1);
  const AutocastBf16 autocast(compute_.precision == Precision::kBFloat16);
  // Flatten is logical (C, H, W order) whatever the layout: the FC weights mean the same.
  return mlpconv->forward(Backbone(rgb.contiguous(at::MemoryFormat::ChannelsLast))).flatten(1);
}

torch::Tensor CalibNetImpl::ForwardFromRgbFeatures(const torch::Tensor& features,
                                                   const torch::Tensor& radar) {
  // On the reference paths (always fp32) the guard and the casts do nothing: head->forward.
  // The output layer in fp32 even under bf16: a correction's w is near 1, where bf16 resolves
  // only 0.004, about the fine stage's whole loss.
  torch::Tensor x;
  {
    const AutocastBf16 autocast(compute_.precision == Precision::kBFloat16);
    const torch::Tensor a = rgb_embedding->forward(features);
    const torch::Tensor b = radar_embedding->forward(radar);
    x = torch::cat({a, b.to(a.scalar_type())}, 1);
    for (auto layer = head->begin(); layer + 1 != head->end(); ++layer) x = layer->forward(x);
  }
  return (head->end() - 1)->forward(x.to(torch::kFloat));
}

torch::Tensor CalibNetImpl::Backbone(const torch::Tensor& input) {
  namespace F = torch::nn::functional;
  torch::Tensor x = input;
  if (!is_training() && !folded_.empty() && x.is_cpu()) {
    for (const FoldedConv& f : folded_) {
      if (f.pad_bottom_right) x = F::pad(x, F::PadFuncOptions({0, 1, 0, 1}));
      x = torch::conv2d(x, f.weight, f.bias, f.stride, f.padding, 1, f.groups).clamp_(0, 6);
    }
    return x;
  }
  for (auto layer = backbone->begin(); layer != backbone->end(); ++layer) {
    auto* bn = layer->ptr()->as<nn::BatchNorm2d>();
    if (bn && x.is_cpu()) {
      x = BatchNormRelu6(x, *bn);
      ++layer;  // the Hardtanh (ReLU6) that follows every batch norm here
    } else {
      x = layer->forward(x);
    }
  }
  return x;
}

void CalibNetImpl::SetCompute(const ComputeOptions& compute) {
  std::string why;
  if (!compute.IsValid(&why)) throw Error(why);
  compute_ = compute;
  compute_.precision = compute.ResolvedPrecision();
  folded_.clear();
  torch::NoGradGuard no_grad;
  const auto format =
      compute.fast_paths ? at::MemoryFormat::ChannelsLast : at::MemoryFormat::Contiguous;
  for (auto& p : parameters()) {
    if (p.dim() == 4) p.set_data(p.contiguous(format));
  }
  for (auto& m : modules(/*include_self=*/false)) {
    if (auto* depthwise = m->as<DepthwiseConv3x3>()) depthwise->set_onednn(compute.fast_paths);
  }
}

void CalibNetImpl::train(bool on) {
  if (on) folded_.clear();
  torch::nn::Module::train(on);
}

void CalibNetImpl::FoldBatchNorm() {
  folded_.clear();
  if (!compute_.fast_paths) return;
  torch::NoGradGuard no_grad;
  FoldedConv f;
  for (const auto& layer : backbone->children()) {
    if (layer->as<nn::ZeroPad2d>()) {
      f.pad_bottom_right = true;
    } else if (auto* conv = layer->as<nn::Conv2d>()) {
      f.weight = conv->weight;
      f.stride = static_cast<int>(conv->options.stride()->at(0));
      f.padding =
          static_cast<int>(c10::get<torch::ExpandingArray<2>>(conv->options.padding())->at(0));
      f.groups = static_cast<int>(conv->options.groups());
    } else if (auto* depthwise = layer->as<DepthwiseConv3x3>()) {
      f.weight = depthwise->weight;
      f.stride = depthwise->stride();
      f.padding = depthwise->padding();
      f.groups = static_cast<int>(depthwise->weight.size(0));
    } else if (auto* bn = layer->as<nn::BatchNorm2d>()) {
      const torch::Tensor scale = bn->weight / (bn->running_var + bn->options.eps()).sqrt();
      f.bias = bn->bias - bn->running_mean * scale;
      f.weight = (f.weight * scale.view({-1, 1, 1, 1})).contiguous(at::MemoryFormat::ChannelsLast);
      folded_.push_back(f);
      f = FoldedConv();
    }
  }
}

void CalibNetImpl::Initialise(std::uint64_t seed) {
  torch::manual_seed(seed);
  torch::NoGradGuard no_grad;
  for (auto& m : modules(/*include_self=*/false)) {
    if (auto* conv = m->as<nn::Conv2d>()) {
      nn::init::orthogonal_(conv->weight);
      if (conv->bias.defined()) nn::init::zeros_(conv->bias);
    } else if (auto* depthwise = m->as<DepthwiseConv3x3>()) {
      nn::init::orthogonal_(depthwise->weight);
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

torch::Tensor EuclideanLoss(const torch::Tensor& q_hat, const torch::Tensor& q,
                            const std::vector<double>& axis_weights) {
  if (axis_weights.size() == 3 &&
      (axis_weights[0] != 1 || axis_weights[1] != 1 || axis_weights[2] != 1)) {
    const torch::Tensor w =
        torch::tensor({1.0, axis_weights[0], axis_weights[1], axis_weights[2]}, q.options());
    return ((q - q_hat) * w).norm(2, {1}).mean();
  }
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

namespace {

// An exception's message without libtorch's C++ backtrace, at most `chars` characters.
std::string Brief(const std::exception& e, std::size_t chars) {
  const auto* c10 = dynamic_cast<const c10::Error*>(&e);
  return std::string(c10 ? c10->what_without_backtrace() : e.what()).substr(0, chars);
}

}  // namespace

void CheckLoadableInAChild(const std::string& path) {
  CheckWeightsArchive(path);
  std::fflush(nullptr);
  constexpr int kLoaded = 0, kThrew = 3;
  const pid_t child = fork();
  if (child < 0) return;  // no child to probe with: the load itself decides
  if (child == 0) {
    // A crash must end the child by its signal, not in a handler that exits (a sanitizer's).
    struct sigaction plain {};
    plain.sa_handler = SIG_DFL;
    for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE}) sigaction(sig, &plain, nullptr);
    try {
      torch::serialize::InputArchive archive;
      archive.load_from(path);
    } catch (...) {
      _exit(kThrew);  // an exception: the load in the parent names it
    }
    _exit(kLoaded);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return;
  }
  if (WIFEXITED(status) && (WEXITSTATUS(status) == kLoaded || WEXITSTATUS(status) == kThrew))
    return;
  throw Error(path +
              ": corrupt or not a radcam checkpoint (libtorch's loader crashed reading it: " +
              (WIFSIGNALED(status) ? std::string(strsignal(WTERMSIG(status)))
                                   : "exit code " + std::to_string(WEXITSTATUS(status))) +
              ")");
}

void ThrowCheckpointError(const std::string& path, const std::exception& e) {
  throw Error(path + ": corrupt or not a radcam checkpoint (" + Brief(e, 160) + ")");
}

void LoadBackbone(CalibNet& net, const std::string& path) {
  CheckLoadableInAChild(path);
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    net->backbone->load(archive);
  } catch (const std::exception& e) {
    throw Error(path + ": not a radcam backbone file: " + Brief(e, 400));
  }
}

namespace {

// Parameters and buffers by their full names, '.' written as '/' (an archive's attribute names
// cannot hold dots): "backbone/conv1/weight".
std::vector<std::pair<std::string, torch::Tensor>> NamedTensors(CalibNet& net) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  auto add = [&](std::string name, const torch::Tensor& t) {
    std::replace(name.begin(), name.end(), '.', '/');
    out.emplace_back(std::move(name), t);
  };
  for (const auto& p : net->named_parameters()) add(p.key(), p.value());
  for (const auto& b : net->named_buffers()) add(b.key(), b.value());
  return out;
}

std::string ShapeText(const torch::Tensor& t) {
  std::string s = "[";
  for (std::int64_t i = 0; i < t.dim(); ++i) s += (i ? ", " : "") + std::to_string(t.size(i));
  return s + "]";
}

}  // namespace

void SaveHalfPrecision(CalibNet& net, const std::string& path) {
  try {
    torch::NoGradGuard no_grad;
    torch::serialize::OutputArchive archive;
    for (const auto& [name, t] : NamedTensors(net)) {
      archive.write(name, t.is_floating_point() ? t.to(torch::kHalf) : t, /*is_buffer=*/true);
    }
    archive.save_to(path);
  } catch (const c10::Error& e) {
    throw Error(path + ": cannot save the weights: " + e.what_without_backtrace());
  }
}

void LoadHalfPrecision(CalibNet& net, const std::string& path) {
  CheckLoadableInAChild(path);
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const std::exception& e) {
    ThrowCheckpointError(path, e);
  }
  torch::NoGradGuard no_grad;
  try {
    for (auto& [name, t] : NamedTensors(net)) {
      torch::Tensor stored;
      if (!archive.try_read(name, stored, /*is_buffer=*/true)) {
        throw Error(path + ": no tensor " + name +
                    " (the weights are of another network than train.yaml describes)");
      }
      if (stored.sizes() != t.sizes()) {
        throw Error(path + ": tensor " + name + " has shape " + ShapeText(stored) +
                    ", the network of train.yaml wants " + ShapeText(t));
      }
      t.copy_(stored.to(t.dtype()));
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // an attribute that is no tensor, a dtype torch refuses
    ThrowCheckpointError(path, e);
  }
}

void LoadWeights(CalibNet& net, const std::string& path) {
  const std::string ext = ".f16.pt";
  if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0) {
    LoadHalfPrecision(net, path);
  } else {
    LoadCheckpoint(net, path);
  }
}

}  // namespace radcam::train
