// The compute paths of compute.h run the same function: the fast fp32 paths within float
// rounding of the reference paths, bf16 within bf16's, and checkpoints load under any of them.

#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "radcam/core/error.h"
#include "radcam/train/network.h"

namespace radcam::train {
namespace {

namespace nn = torch::nn;

double MaxAbs(const torch::Tensor& t) { return t.abs().max().item<double>(); }
// Largest difference against the reference's largest magnitude.
double RelativeError(const torch::Tensor& a, const torch::Tensor& reference) {
  return MaxAbs(a.to(torch::kFloat) - reference) / std::max(1e-12, MaxAbs(reference));
}

const ComputeOptions kReference{false, Precision::kFloat32};
const ComputeOptions kFast{true, Precision::kFloat32};
const ComputeOptions kFastBf16{true, Precision::kBFloat16};

nn::BatchNorm2d MakeBatchNorm(int channels) {
  nn::BatchNorm2d bn(nn::BatchNorm2dOptions(channels).eps(1e-3).momentum(0.01));
  torch::NoGradGuard no_grad;
  bn->weight.uniform_(0.5, 1.5);
  bn->bias.uniform_(-1, 5);
  bn->running_mean.uniform_(-1, 1);
  bn->running_var.uniform_(0.5, 2);
  return bn;
}

// Activations that reach both of ReLU6's bounds, with a mean far from 0 (the variance must not
// come from E[x^2] - mean^2).
torch::Tensor Activations() {
  return (torch::randn({4, 24, 9, 13}) * 3 + 40).contiguous(at::MemoryFormat::ChannelsLast);
}

GTEST_TEST(BatchNormRelu6, EqualsBatchNormThenReLU6InTraining) {
  torch::manual_seed(1);
  nn::BatchNorm2d fused = MakeBatchNorm(24), reference = MakeBatchNorm(24);
  {
    torch::NoGradGuard no_grad;
    reference->weight.copy_(fused->weight);
    reference->bias.copy_(fused->bias);
    reference->running_mean.copy_(fused->running_mean);
    reference->running_var.copy_(fused->running_var);
  }
  const torch::Tensor x = Activations().requires_grad_(true);
  const torch::Tensor x2 = x.detach().clone().requires_grad_(true);
  const torch::Tensor a = BatchNormRelu6(x, *fused);
  const torch::Tensor b = torch::clamp(reference->forward(x2), 0, 6);
  EXPECT_TRUE(a.is_contiguous(at::MemoryFormat::ChannelsLast));
  EXPECT_GT((b == 0).sum().item<int>(), 100);  // both bounds are reached
  EXPECT_GT((b == 6).sum().item<int>(), 10);
  EXPECT_LT(MaxAbs(a - b), 2e-5);
  EXPECT_LT(MaxAbs(fused->running_mean - reference->running_mean), 1e-5);
  EXPECT_LT(MaxAbs(fused->running_var - reference->running_var), 1e-4);
  EXPECT_EQ(fused->num_batches_tracked.item<int64_t>(), 1);

  const torch::Tensor upstream = torch::randn(a.sizes());
  (a * upstream).sum().backward();
  (b * upstream).sum().backward();
  EXPECT_LT(RelativeError(x.grad(), x2.grad()), 1e-4);
  EXPECT_LT(RelativeError(fused->weight.grad(), reference->weight.grad()), 1e-4);
  EXPECT_LT(RelativeError(fused->bias.grad(), reference->bias.grad()), 1e-5);
}

GTEST_TEST(BatchNormRelu6, UsesTheRunningStatisticsInEvaluation) {
  torch::manual_seed(2);
  nn::BatchNorm2d bn = MakeBatchNorm(24);
  bn->eval();
  const torch::Tensor x =
      (torch::randn({2, 24, 5, 7}) * 2 + 1).contiguous(at::MemoryFormat::ChannelsLast);
  const torch::Tensor running_mean = bn->running_mean.clone();
  const torch::Tensor expected = torch::clamp(
      (x - bn->running_mean.view({1, -1, 1, 1})) /
              (bn->running_var.view({1, -1, 1, 1}) + 1e-3).sqrt() * bn->weight.view({1, -1, 1, 1}) +
          bn->bias.view({1, -1, 1, 1}),
      0, 6);
  EXPECT_LT(MaxAbs(BatchNormRelu6(x, *bn) - expected), 1e-5);
  EXPECT_TRUE(torch::equal(bn->running_mean, running_mean));  // untouched
}

GTEST_TEST(BatchNormRelu6, Bf16WithinItsRounding) {
  torch::manual_seed(3);
  nn::BatchNorm2d a = MakeBatchNorm(24), b = MakeBatchNorm(24);
  {
    torch::NoGradGuard no_grad;
    b->weight.copy_(a->weight);
    b->bias.copy_(a->bias);
  }
  const torch::Tensor x = Activations().to(torch::kBFloat16);
  const torch::Tensor y = BatchNormRelu6(x, *a);
  EXPECT_EQ(y.scalar_type(), torch::kBFloat16);
  // Against float on the same (already rounded) input: one bf16 rounding of the output, 2^-8.
  const torch::Tensor reference = BatchNormRelu6(x.to(torch::kFloat), *b);
  EXPECT_LT(RelativeError(y, reference), 1.0 / 128);
  EXPECT_THROW(BatchNormRelu6(x.to(torch::kDouble), *a), c10::Error);
}

// A network whose batch norms have seen data (running statistics away from 0 and 1).
CalibNet MakeNet(std::uint64_t seed) {
  NetworkOptions o;
  o.width_px = 64;
  o.height_px = 40;
  o.dropout = 0;  // the same function in training mode on every path
  CalibNet net(o);
  net->Initialise(seed);
  net->train();
  torch::NoGradGuard no_grad;
  for (int i = 0; i < 20; ++i)
    net->forward(torch::randn({4, 3, 40, 64}) + 0.5, torch::rand({4, 1, 40, 64}));
  return net;
}

void CopyWeights(CalibNet& from, CalibNet& to) {
  torch::NoGradGuard no_grad;
  auto dst = to->named_parameters(), dst_buffers = to->named_buffers();
  for (const auto& p : from->named_parameters()) dst[p.key()].copy_(p.value());
  for (const auto& b : from->named_buffers()) dst_buffers[b.key()].copy_(b.value());
}

struct Pass {
  torch::Tensor out;
  std::vector<torch::Tensor> grads;
};

Pass TrainingPass(CalibNet& net, const torch::Tensor& rgb, const torch::Tensor& radar) {
  net->train();
  net->zero_grad();
  Pass p;
  p.out = net->forward(rgb, radar);
  (p.out * torch::tensor({1.0f, -2.0f, 0.5f, 3.0f})).sum().backward();
  for (const auto& param : net->parameters()) p.grads.push_back(param.grad().clone());
  return p;
}

GTEST_TEST(CalibNet, FastPathsComputeTheReferenceFunction) {
  torch::set_num_threads(2);
  torch::manual_seed(4);
  CalibNet reference = MakeNet(5);
  const torch::Tensor rgb = torch::randn({4, 3, 40, 64}), radar = torch::rand({4, 1, 40, 64});
  for (const ComputeOptions& compute : {kFast, kFastBf16}) {
    const bool bf16 = compute.precision == Precision::kBFloat16;
    SCOPED_TRACE(bf16 ? "bf16" : "fp32");
    CalibNet fast = MakeNet(6);
    CopyWeights(reference, fast);
    fast->SetCompute(compute);
    // Training mode: batch statistics, then the gradient of every parameter.
    const Pass a = TrainingPass(reference, rgb, radar), b = TrainingPass(fast, rgb, radar);
    EXPECT_EQ(b.out.scalar_type(), torch::kFloat);
    EXPECT_LT(RelativeError(b.out, a.out), bf16 ? 0.05 : 1e-4);
    ASSERT_EQ(a.grads.size(), b.grads.size());
    // bf16 gradients through batch norm are noisy element by element (PyTorch's own autocast
    // gives the same spread on this network) but point the same way. Where oneDNN emulates
    // bf16 (no avx512_bf16 or AMX: `auto` then trains in fp32) its kernels round differently:
    // on a Zen CPU with AVX2 only, the first batch norm's scale (parameter 1, 32 values) came to
    // 0.745 and every other parameter to over 0.94.
    const double min_cosine = CpuHasNativeBf16() ? 0.85 : 0.7;
    for (std::size_t i = 0; i < a.grads.size(); ++i) {
      if (bf16) {
        EXPECT_GT(
            torch::cosine_similarity(b.grads[i].flatten(), a.grads[i].flatten(), 0).item<double>(),
            min_cosine)
            << "parameter " << i;
      } else {
        EXPECT_LT(RelativeError(b.grads[i], a.grads[i]), 2e-3) << "parameter " << i;
      }
    }
    // Evaluation mode, with batch norm folded into the convolutions and without.
    torch::NoGradGuard no_grad;
    reference->eval();
    fast->eval();
    const torch::Tensor expected = reference->forward(rgb, radar);
    EXPECT_LT(RelativeError(fast->forward(rgb, radar), expected), bf16 ? 0.05 : 1e-4);
    fast->FoldBatchNorm();
    EXPECT_LT(RelativeError(fast->forward(rgb, radar), expected), bf16 ? 0.05 : 1e-4);
    EXPECT_LT(RelativeError(fast->ForwardFromRgbFeatures(fast->RgbFeatures(rgb), radar), expected),
              bf16 ? 0.05 : 1e-4);
    fast->train();  // drops the folded weights: training runs the live ones
    fast->eval();
    EXPECT_LT(RelativeError(fast->forward(rgb, radar), expected), bf16 ? 0.05 : 1e-4);
  }
}

class CalibNetCheckpoint : public test::TempDirTest {};

TEST_F(CalibNetCheckpoint, LoadsAndPredictsTheSameOnEveryPath) {
  torch::manual_seed(7);
  CalibNet trained = MakeNet(8);
  trained->SetCompute(kFast);  // channels-last weights in the file
  trained->eval();
  const std::string path = (dir_ / "net.pt").string();
  torch::save(trained, path);
  const torch::Tensor rgb = torch::randn({2, 3, 40, 64}), radar = torch::rand({2, 1, 40, 64});
  torch::NoGradGuard no_grad;
  const torch::Tensor expected = trained->forward(rgb, radar);
  for (const ComputeOptions& compute : {kReference, kFast, kFastBf16}) {
    CalibNet loaded = MakeNet(9);
    LoadCheckpoint(loaded, path);
    loaded->eval();
    loaded->SetCompute(compute);
    loaded->FoldBatchNorm();
    EXPECT_LT(RelativeError(loaded->forward(rgb, radar), expected),
              compute.precision == Precision::kBFloat16 ? 0.05 : 1e-4)
        << compute.fast_paths << " " << static_cast<int>(compute.precision);
  }
}

GTEST_TEST(ComputeOptions, AutoPrecisionIsBf16OnlyWhereTheCpuComputesIt) {
  EXPECT_EQ((ComputeOptions{true, Precision::kAuto}).ResolvedPrecision(),
            CpuHasNativeBf16() ? Precision::kBFloat16 : Precision::kFloat32);
  EXPECT_EQ((ComputeOptions{false, Precision::kAuto}).ResolvedPrecision(), Precision::kFloat32);
  EXPECT_EQ(kFast.ResolvedPrecision(), Precision::kFloat32);
  CalibNet net;
  net->SetCompute(ComputeOptions{});
  EXPECT_NE(net->compute().precision, Precision::kAuto);  // decided once, when set
}

// The training log's compute line: an explicit bf16 on a CPU that only emulates it must say so,
// since it trains slower than fp32 there (docs/experiments/speed.md, "Speed").
GTEST_TEST(ComputeOptions, DescribeSaysWhatThisCpuComputesAndWhy) {
  const bool native = CpuHasNativeBf16();
  EXPECT_EQ((ComputeOptions{true, Precision::kAuto}).Describe(),
            native ? "fast paths, bf16 (auto: this CPU computes bf16 natively)"
                   : "fast paths, fp32 (auto: this CPU has no native bf16)");
  EXPECT_EQ((ComputeOptions{false, Precision::kAuto}).Describe(),
            "reference paths, fp32 (auto: bf16 needs the fast paths)");
  EXPECT_EQ(kFast.Describe(), "fast paths, fp32");
  EXPECT_EQ(kReference.Describe(), "reference paths, fp32");
  EXPECT_EQ(kFastBf16.Describe(),
            native ? "fast paths, bf16"
                   : "fast paths, bf16 (this CPU has no native bf16: oneDNN emulates it, slower "
                     "than fp32; auto would take fp32)");
}

// With every core kept busy by this test, fewer threads than cores are left for torch.
GTEST_TEST(IdleCores, CountsTheCoresOtherWorkLeavesIdle) {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  const int idle = IdleCores(0.1);
  EXPECT_GE(idle, 1);
  EXPECT_LE(idle, cores);
  if (cores < 2) GTEST_SKIP() << "one core: nothing to share";
  std::atomic<bool> stop{false};
  std::vector<std::thread> spinners;
  for (int i = 0; i < cores; ++i) {
    spinners.emplace_back([&] {
      while (!stop.load(std::memory_order_relaxed)) {
      }
    });
  }
  const int while_busy = IdleCores(0.3);
  stop = true;
  for (auto& t : spinners) t.join();
  EXPECT_LT(while_busy, cores);
}

GTEST_TEST(ComputeOptions, Bf16NeedsTheFastPaths) {
  std::string why;
  EXPECT_TRUE(kFastBf16.IsValid(&why));
  EXPECT_FALSE((ComputeOptions{false, Precision::kBFloat16}).IsValid(&why));
  EXPECT_NE(why.find("compute.precision bf16 needs compute.fast_paths"), std::string::npos) << why;
  CalibNet net;
  EXPECT_THROW(net->SetCompute(ComputeOptions{false, Precision::kBFloat16}), Error);
}

}  // namespace
}  // namespace radcam::train
