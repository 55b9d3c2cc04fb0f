#include <algorithm>
#include <cmath>
#include <vector>

#include <ATen/Parallel.h>

#include "radcam/core/target_clones.h"
#include "radcam/train/network.h"

namespace radcam::train {
namespace {

using torch::Tensor;
using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

constexpr int64_t kGrain = 1024;  // pixels per parallel chunk
constexpr int64_t kBlock = 128;   // pixels summed in float before the double accumulators
constexpr int64_t kChunk = 4096;  // pixels per partial sum (fixed: results independent of threads)

template <class T>
inline float ToFloat(T v) {
  return static_cast<float>(v);
}

// Runs body<T>() with T the element type of x: float or c10::BFloat16.
template <class Body>
void Dispatch(const Tensor& x, const Body& body) {
  if (x.scalar_type() == torch::kFloat) {
    body(float{});
  } else if (x.scalar_type() == torch::kBFloat16) {
    body(c10::BFloat16{});
  } else {
    TORCH_CHECK(false, "BatchNormRelu6: float or bfloat16 activations, got ", x.scalar_type());
  }
}
inline float Relu6(float v) { return std::min(6.0f, std::max(0.0f, v)); }
// The ReLU6 gradient passes where Hardtanh's does, strictly inside (0, 6): 1 or 0, computed
// without a branch (a branch on this mask mispredicts half the time and cost 4x).
inline float Inside(float pre) {
  return static_cast<float>(static_cast<int>(pre > 0.0f) & static_cast<int>(pre < 6.0f));
}

// Per-channel sums over P pixels of C channels: blocks summed in float, blocks into fixed chunks
// in double, the chunks in order, so the result does not depend on the thread count or timing
// (seeded training reproduces) and 10^5 pixels per channel lose no precision that matters.
template <class Body>
void ChannelSums(int64_t P, int64_t C, double* sum_a, double* sum_b, const Body& body) {
  const int64_t chunks = (P + kChunk - 1) / kChunk;
  std::vector<double> partial(static_cast<std::size_t>(chunks * 2 * C), 0.0);
  at::parallel_for(0, chunks, 1, [&](int64_t first, int64_t last) {
    std::vector<float> fa(C), fb(C);
    for (int64_t chunk = first; chunk < last; ++chunk) {
      double* a = partial.data() + chunk * 2 * C;
      double* b = a + C;
      const int64_t end = std::min(P, (chunk + 1) * kChunk);
      for (int64_t p0 = chunk * kChunk; p0 < end; p0 += kBlock) {
        std::fill(fa.begin(), fa.end(), 0.0f);
        std::fill(fb.begin(), fb.end(), 0.0f);
        body(p0, std::min(end, p0 + kBlock), fa.data(), fb.data());
        for (int64_t c = 0; c < C; ++c) a[c] += fa[c], b[c] += fb[c];
      }
    }
  });
  for (int64_t chunk = 0; chunk < chunks; ++chunk) {
    const double* a = partial.data() + chunk * 2 * C;
    for (int64_t c = 0; c < C; ++c) sum_a[c] += a[c], sum_b[c] += a[C + c];
  }
}

// The loops over pixels and channels, for one range of pixels. The bodies are templates on the
// activation type; the wrappers below are compiled for several instruction sets and picked at
// load time (GCC's target_clones: Debian builds for baseline x86-64, whose 4-wide SSE left the
// backward compute-bound at 2x ATen's time).
template <class T>
[[gnu::always_inline]] inline void ForwardBody(const T* __restrict x, T* __restrict y,
                                               int64_t begin, int64_t end, int64_t C,
                                               const float* __restrict scale,
                                               const float* __restrict shift) {
  for (int64_t p = begin; p < end; ++p) {
    const T* __restrict in = x + p * C;
    T* __restrict out = y + p * C;
    for (int64_t c = 0; c < C; ++c) out[c] = T(Relu6(ToFloat(in[c]) * scale[c] + shift[c]));
  }
}

template <class T>
[[gnu::always_inline]] inline void MomentsBody(const T* __restrict x, int64_t begin, int64_t end,
                                               int64_t C, const float* __restrict x0,
                                               float* __restrict fs, float* __restrict fq) {
  for (int64_t p = begin; p < end; ++p) {
    const T* __restrict in = x + p * C;
    for (int64_t c = 0; c < C; ++c) {
      const float d = ToFloat(in[c]) - x0[c];
      fs[c] += d;
      fq[c] += d * d;
    }
  }
}

// Per channel: the affine of the forward (x scale + shift), the statistics it came from, and for
// the input gradient the means of g' and g' xhat (0 with running statistics).
struct ChannelParams {
  int64_t C = 0;
  const float *scale = nullptr, *shift = nullptr, *mean = nullptr, *invstd = nullptr;
  const float *k_g = nullptr, *k_gx = nullptr;
};

template <class T>
[[gnu::always_inline]] inline void BackwardSumsBody(const T* __restrict x, const T* __restrict g,
                                                    int64_t begin, int64_t end,
                                                    const ChannelParams& ch, float* __restrict fg,
                                                    float* __restrict fgx) {
  const int64_t C = ch.C;
  const float* __restrict scale = ch.scale;
  const float* __restrict shift = ch.shift;
  const float* __restrict mean = ch.mean;
  const float* __restrict invstd = ch.invstd;
  for (int64_t p = begin; p < end; ++p) {
    const T* __restrict in = x + p * C;
    const T* __restrict gr = g + p * C;
    for (int64_t c = 0; c < C; ++c) {
      const float v = ToFloat(in[c]);
      const float gm = Inside(v * scale[c] + shift[c]) * ToFloat(gr[c]);
      fg[c] += gm;
      fgx[c] += gm * (v - mean[c]) * invstd[c];
    }
  }
}

template <class T>
[[gnu::always_inline]] inline void BackwardInputBody(const T* __restrict x, const T* __restrict g,
                                                     T* __restrict dx, int64_t begin, int64_t end,
                                                     const ChannelParams& ch) {
  const int64_t C = ch.C;
  const float* __restrict scale = ch.scale;
  const float* __restrict shift = ch.shift;
  const float* __restrict mean = ch.mean;
  const float* __restrict invstd = ch.invstd;
  const float* __restrict k_g = ch.k_g;
  const float* __restrict k_gx = ch.k_gx;
  for (int64_t p = begin; p < end; ++p) {
    const T* __restrict in = x + p * C;
    const T* __restrict gr = g + p * C;
    T* __restrict out = dx + p * C;
    for (int64_t c = 0; c < C; ++c) {
      const float v = ToFloat(in[c]);
      const float gm = Inside(v * scale[c] + shift[c]) * ToFloat(gr[c]);
      out[c] = T(scale[c] * (gm - k_g[c] - (v - mean[c]) * invstd[c] * k_gx[c]));
    }
  }
}

#define RADCAM_RANGE_KERNELS(T)                                                                 \
  RADCAM_CLONES void ForwardRange(const T* x, T* y, int64_t b, int64_t e, int64_t C,            \
                                  const float* scale, const float* shift) {                     \
    ForwardBody<T>(x, y, b, e, C, scale, shift);                                                \
  }                                                                                             \
  RADCAM_CLONES void MomentsRange(const T* x, int64_t b, int64_t e, int64_t C, const float* x0, \
                                  float* fs, float* fq) {                                       \
    MomentsBody<T>(x, b, e, C, x0, fs, fq);                                                     \
  }                                                                                             \
  RADCAM_CLONES void BackwardSumsRange(const T* x, const T* g, int64_t b, int64_t e,            \
                                       const ChannelParams& ch, float* fg, float* fgx) {        \
    BackwardSumsBody<T>(x, g, b, e, ch, fg, fgx);                                               \
  }                                                                                             \
  RADCAM_CLONES void BackwardInputRange(const T* x, const T* g, T* dx, int64_t b, int64_t e,    \
                                        const ChannelParams& ch) {                              \
    BackwardInputBody<T>(x, g, dx, b, e, ch);                                                   \
  }
RADCAM_RANGE_KERNELS(float)
RADCAM_RANGE_KERNELS(c10::BFloat16)
#undef RADCAM_RANGE_KERNELS

template <class T>
void Forward(const T* x, T* y, int64_t P, int64_t C, const float* scale, const float* shift) {
  at::parallel_for(0, P, kGrain, [&](int64_t begin, int64_t end) {
    ForwardRange(x, y, begin, end, C, scale, shift);
  });
}

// Shifted sums (x - x_0) and (x - x_0)^2: the variance without the cancellation of E[x^2] - m^2
// when the mean is large against the spread.
template <class T>
void Moments(const T* x, int64_t P, int64_t C, std::vector<double>* mean,
             std::vector<double>* var) {
  std::vector<float> x0(C);
  for (int64_t c = 0; c < C; ++c) x0[c] = ToFloat(x[c]);
  std::vector<double> s(C, 0.0), q(C, 0.0);
  ChannelSums(P, C, s.data(), q.data(), [&](int64_t b, int64_t e, float* fs, float* fq) {
    MomentsRange(x, b, e, C, x0.data(), fs, fq);
  });
  mean->resize(C);
  var->resize(C);
  for (int64_t c = 0; c < C; ++c) {
    const double m = s[c] / P;
    (*mean)[c] = x0[c] + m;
    (*var)[c] = std::max(0.0, q[c] / P - m * m);
  }
}

// sum_g = sum of g' and sum_gx = sum of g' xhat, g' = g where ReLU6 passes (x scale + shift).
template <class T>
void BackwardSums(const T* x, const T* g, int64_t P, const ChannelParams& ch, double* sum_g,
                  double* sum_gx) {
  ChannelSums(P, ch.C, sum_g, sum_gx, [&](int64_t b, int64_t e, float* fg, float* fgx) {
    BackwardSumsRange(x, g, b, e, ch, fg, fgx);
  });
}

// dx = scale (g' - mean(g') - xhat mean(g' xhat)); k_g = k_gx = 0 with running statistics.
template <class T>
void BackwardInput(const T* x, const T* g, T* dx, int64_t P, const ChannelParams& ch) {
  at::parallel_for(0, P, kGrain, [&](int64_t begin, int64_t end) {
    BackwardInputRange(x, g, dx, begin, end, ch);
  });
}

Tensor FloatVector(const std::vector<double>& v) {
  return torch::tensor(std::vector<float>(v.begin(), v.end()));
}

struct Function : public torch::autograd::Function<Function> {
  // Saved: x, weight, and per channel mean, invstd (the statistics used), and whether they are
  // the batch's own (so the backward has the statistics' terms).
  // NOLINTNEXTLINE(readability-function-size): allowlisted; autograd passes the tensors a
  // backward needs as forward's own parameters, so they cannot be gathered into a struct.
  static Tensor forward(AutogradContext* ctx, const Tensor& input, const Tensor& weight,
                        const Tensor& bias, Tensor running_mean, Tensor running_var,
                        double momentum, double eps, bool batch_stats) {
    const Tensor x = input.contiguous(at::MemoryFormat::ChannelsLast);
    const int64_t C = x.size(1), P = x.numel() / C;
    std::vector<double> mean, var;
    if (batch_stats) {
      Dispatch(x, [&](auto zero) {
        using scalar_t = decltype(zero);
        Moments(x.data_ptr<scalar_t>(), P, C, &mean, &var);
      });
      if (running_mean.defined()) {
        torch::NoGradGuard no_grad;
        const double unbiased = P > 1 ? static_cast<double>(P) / (P - 1) : 1.0;
        std::vector<double> unbiased_var(var);
        for (double& v : unbiased_var) v *= unbiased;
        running_mean.mul_(1 - momentum).add_(FloatVector(mean), momentum);
        running_var.mul_(1 - momentum).add_(FloatVector(unbiased_var), momentum);
      }
    } else {
      const Tensor rm = running_mean.to(torch::kDouble).contiguous(),
                   rv = running_var.to(torch::kDouble).contiguous();
      mean.assign(rm.data_ptr<double>(), rm.data_ptr<double>() + C);
      var.assign(rv.data_ptr<double>(), rv.data_ptr<double>() + C);
    }
    const Tensor w = weight.to(torch::kDouble).contiguous(),
                 b = bias.to(torch::kDouble).contiguous();
    std::vector<float> scale(C), shift(C), mean_f(C), invstd(C);
    for (int64_t c = 0; c < C; ++c) {
      const double s = 1.0 / std::sqrt(var[c] + eps);
      invstd[c] = static_cast<float>(s);
      mean_f[c] = static_cast<float>(mean[c]);
      scale[c] = static_cast<float>(w.data_ptr<double>()[c] * s);
      shift[c] =
          static_cast<float>(b.data_ptr<double>()[c] - mean[c] * w.data_ptr<double>()[c] * s);
    }
    Tensor y = torch::empty_like(x, at::MemoryFormat::ChannelsLast);
    Dispatch(x, [&](auto zero) {
      using scalar_t = decltype(zero);
      Forward(x.data_ptr<scalar_t>(), y.data_ptr<scalar_t>(), P, C, scale.data(), shift.data());
    });
    ctx->save_for_backward({x});
    ctx->saved_data["scale"] = torch::tensor(scale);
    ctx->saved_data["shift"] = torch::tensor(shift);
    ctx->saved_data["mean"] = torch::tensor(mean_f);
    ctx->saved_data["invstd"] = torch::tensor(invstd);
    ctx->saved_data["batch_stats"] = batch_stats;
    return y;
  }

  static tensor_list backward(AutogradContext* ctx, tensor_list grads) {
    const Tensor x = ctx->get_saved_variables()[0];
    const Tensor g = grads[0].to(x.scalar_type()).contiguous(at::MemoryFormat::ChannelsLast);
    const Tensor scale = ctx->saved_data["scale"].toTensor(),
                 shift = ctx->saved_data["shift"].toTensor(),
                 mean = ctx->saved_data["mean"].toTensor(),
                 invstd = ctx->saved_data["invstd"].toTensor();
    const bool batch_stats = ctx->saved_data["batch_stats"].toBool();
    const int64_t C = x.size(1), P = x.numel() / C;
    std::vector<double> sum_g(C, 0.0), sum_gx(C, 0.0);
    ChannelParams ch;
    ch.C = C;
    ch.scale = scale.data_ptr<float>();
    ch.shift = shift.data_ptr<float>();
    ch.mean = mean.data_ptr<float>();
    ch.invstd = invstd.data_ptr<float>();
    Dispatch(x, [&](auto zero) {
      using scalar_t = decltype(zero);
      BackwardSums(x.data_ptr<scalar_t>(), g.data_ptr<scalar_t>(), P, ch, sum_g.data(),
                   sum_gx.data());
    });
    std::vector<float> k_g(C, 0.0f), k_gx(C, 0.0f);
    if (batch_stats) {
      for (int64_t c = 0; c < C; ++c) {
        k_g[c] = static_cast<float>(sum_g[c] / P);
        k_gx[c] = static_cast<float>(sum_gx[c] / P);
      }
    }
    ch.k_g = k_g.data();
    ch.k_gx = k_gx.data();
    Tensor dx = torch::empty_like(x, at::MemoryFormat::ChannelsLast);
    Dispatch(x, [&](auto zero) {
      using scalar_t = decltype(zero);
      BackwardInput(x.data_ptr<scalar_t>(), g.data_ptr<scalar_t>(), dx.data_ptr<scalar_t>(), P, ch);
    });
    return {
        dx,      FloatVector(sum_gx), FloatVector(sum_g), Tensor(), Tensor(), Tensor(), Tensor(),
        Tensor()};
  }
};

}  // namespace

Tensor BatchNormRelu6(const Tensor& x, torch::nn::BatchNorm2dImpl& bn) {
  const bool batch_stats = bn.is_training() || !bn.options.track_running_stats();
  if (bn.is_training() && bn.options.track_running_stats()) bn.num_batches_tracked += 1;
  const double momentum = bn.options.momentum().value_or(0.1);
  return Function::apply(x, bn.weight, bn.bias, bn.running_mean, bn.running_var, momentum,
                         bn.options.eps(), batch_stats);
}

}  // namespace radcam::train
