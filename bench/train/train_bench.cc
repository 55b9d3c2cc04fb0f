// Training throughput and inference latency of radcam's network on each compute path, against
// the identical network in Python PyTorch (Debian's python3-torch, same threads, same batch)
// measured in the same run, with the machine's SGEMM peak to put the rates in GFLOP/s.
//   radcam_bench_train [THREADS] [STEPS] [--profile]
// --profile adds the time per layer (forward, backward) and per phase of a training step.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "radcam/core/memory.h"
#include "radcam/core/projection.h"
#include "radcam/core/random.h"
#include "radcam/core/rotation.h"
#include "radcam/train/cascade.h"
#include "radcam/train/model.h"
#include "radcam/train/network.h"
#include "radcam/train/sample.h"

namespace {

namespace fs = std::filesystem;
namespace rt = radcam::train;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

constexpr int kBatch = 16, kH = 150, kW = 240;

struct Path {
  const char* name;
  rt::ComputeOptions compute;
};
const Path kPaths[] = {{"reference fp32", {false, rt::Precision::kFloat32}},
                       {"fast fp32", {true, rt::Precision::kFloat32}},
                       {"fast bf16", {true, rt::Precision::kBFloat16}}};

// 2-thread SGEMM peak: the best of a few 2048^3 products through torch::mm (OpenBLAS).
double SgemmGflops() {
  const torch::Tensor a = torch::randn({2048, 2048}), b = torch::randn({2048, 2048});
  torch::Tensor c = torch::mm(a, b);
  double best = 0;
  for (int r = 0; r < 5; ++r) {
    const auto t = Clock::now();
    c = torch::mm(a, b);
    best = std::max(best, 2.0 * 2048 * 2048 * 2048 / Seconds(t) / 1e9);
  }
  return best;
}

// Multiply-accumulates of one forward pass of one sample, layer by layer from the shapes.
double ForwardMacs(rt::CalibNet& net) {
  torch::NoGradGuard no_grad;
  net->eval();
  double macs = 0;
  torch::Tensor x = torch::zeros({1, 3, kH, kW});
  auto walk = [&](torch::nn::Sequential& seq) {
    for (auto& layer : *seq) {
      const torch::Tensor y = layer.forward(x);
      if (auto* conv = layer.ptr()->as<torch::nn::Conv2d>()) {
        macs += static_cast<double>(y.numel()) * conv->weight[0].numel();
      } else if (layer.ptr()->as<rt::DepthwiseConv3x3>()) {
        macs += static_cast<double>(y.numel()) * 9;
      } else if (auto* fc = layer.ptr()->as<torch::nn::Linear>()) {
        macs += static_cast<double>(fc->weight.numel());
      }
      x = y;
    }
  };
  walk(net->backbone);
  walk(net->mlpconv);
  walk(net->rgb_embedding);
  x = torch::zeros({1, 1, kH, kW});
  walk(net->radar_embedding);
  x = torch::zeros({1, 100});
  walk(net->head);
  return macs;
}

struct TrainTiming {
  double samples_per_s = 0, forward_ms = 0, backward_ms = 0, step_ms = 0;
};

TrainTiming TimeTraining(const rt::ComputeOptions& compute, int steps) {
  torch::manual_seed(1);
  rt::CalibNet net;
  net->Initialise(1);
  net->SetCompute(compute);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(0.002));
  const torch::Tensor rgb = torch::randn({kBatch, 3, kH, kW})
                                .contiguous(compute.fast_paths ? at::MemoryFormat::ChannelsLast
                                                               : at::MemoryFormat::Contiguous),
                      radar = torch::rand({kBatch, 1, kH, kW}), q = torch::randn({kBatch, 4});
  net->train();
  TrainTiming t;
  Clock::time_point t0;
  for (int step = 0; step < steps + 2; ++step) {
    if (step == 2) t0 = Clock::now(), t = TrainTiming();
    const auto a = Clock::now();
    adam.zero_grad();
    const torch::Tensor loss = rt::EuclideanLoss(net->forward(rgb, radar), q);
    const auto b = Clock::now();
    loss.backward();
    const auto c = Clock::now();
    adam.step();
    t.forward_ms += 1e3 * std::chrono::duration<double>(b - a).count() / steps;
    t.backward_ms += 1e3 * std::chrono::duration<double>(c - b).count() / steps;
    t.step_ms += 1e3 * Seconds(c) / steps;
  }
  t.samples_per_s = steps * kBatch / Seconds(t0);
  return t;
}

// A model folder of two untrained nets, for timing the real inference path.
fs::path WriteModel() {
  const fs::path dir =
      fs::temp_directory_path() / ("radcam_bench_train_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* stage : {"coarse", "fine"}) {
    rt::CalibNet net;
    net->Initialise(stage[0] == 'c' ? 1 : 2);
    torch::save(net, (dir / (std::string(stage) + ".pt")).string());
  }
  std::ofstream(dir / "train.yaml") << "epochs: 1\n";
  std::ofstream(dir / "normalisation.yaml")
      << "mean_bgr: [0.4, 0.4, 0.4]\nstd_bgr: [0.25, 0.25, 0.25]\nradar_scale: 30\n";
  return dir;
}

// Inference per frame, batch 1: coarse, re-projection of 27 detections, fine, through
// CascadeModel::Run (what radcam calibrate and the temporal protocol run).
double TimeInference(const fs::path& model, const rt::ComputeOptions& compute, int threads) {
  const rt::CascadeModel cascade = rt::CascadeModel::Load(model.string(), threads, compute);
  const radcam::CameraModel camera =
      radcam::CameraModel::FromFocalLength(25, 5.86, 1920, 1200).Rescaled(kW, kH);
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  std::vector<Eigen::Vector3d> points;
  radcam::Rng rng(3);
  for (int i = 0; i < 27; ++i)
    points.emplace_back(rng.Uniform(50, 200), rng.Uniform(-5, 5), rng.Uniform(-1, 1));
  cv::Mat image(kH, kW, CV_8UC3);
  cv::randu(image, 0, 255);
  const int runs = 40;
  Clock::time_point t0;
  for (int i = 0; i < runs + 3; ++i) {
    if (i == 3) t0 = Clock::now();
    cascade.Run(image, camera, H, points);
  }
  return 1e3 * Seconds(t0) / runs;
}

// Forward and backward of each layer alone, on the input the layers before it give.
void ProfileLayers(const rt::ComputeOptions& compute) {
  torch::manual_seed(1);
  rt::CalibNet net;
  net->Initialise(1);
  net->SetCompute(compute);
  net->train();
  std::printf("\n| %s: layer | output | forward ms | backward ms |\n|---|---|---|---|\n",
              compute.fast_paths ? "fast fp32" : "reference fp32");
  torch::Tensor x = torch::randn({kBatch, 3, kH, kW});
  if (compute.fast_paths) x = x.contiguous(at::MemoryFormat::ChannelsLast);
  const int reps = 5;
  double total_f = 0, total_b = 0;
  auto walk = [&](const char* name, torch::nn::Sequential& seq) {
    int i = 0;
    for (auto layer = seq->begin(); layer != seq->end(); ++layer, ++i) {
      const torch::Tensor in = x.detach().requires_grad_(true);
      // On the fast paths a batch norm and its ReLU6 run as one fused layer.
      auto* bn = layer->ptr()->as<torch::nn::BatchNorm2d>();
      const bool fused = compute.fast_paths && bn;
      auto forward = [&] {
        if (!fused) return layer->forward(in);
        return rt::BatchNormRelu6(in, *bn);
      };
      torch::Tensor y = forward();
      const torch::Tensor g = torch::randn_like(y);
      y.backward(g);
      double f = 0, b = 0;
      for (int r = 0; r < reps; ++r) {
        auto t = Clock::now();
        y = forward();
        f += 1e3 * Seconds(t) / reps;
        t = Clock::now();
        y.backward(g);
        b += 1e3 * Seconds(t) / reps;
      }
      std::string label = layer->ptr()->name();
      if (label.rfind("torch::nn::", 0) == 0) label = label.substr(11);
      if (label.rfind("radcam::train::", 0) == 0) label = label.substr(15);
      if (label.size() > 4 && label.compare(label.size() - 4, 4, "Impl") == 0)
        label.resize(label.size() - 4);
      if (fused) label += " + ReLU6 (fused)", ++layer;
      std::printf("| %s.%d %s | %s | %.2f | %.2f |\n", name, i, label.c_str(),
                  c10::str(y.sizes()).c_str(), f, b);
      total_f += f, total_b += b;
      x = y.detach();
    }
  };
  walk("backbone", net->backbone);
  walk("mlpconv", net->mlpconv);
  walk("rgb_embedding", net->rgb_embedding);
  x = torch::rand({kBatch, 1, kH, kW});
  walk("radar_embedding", net->radar_embedding);
  x = torch::randn({kBatch, 100});
  walk("head", net->head);
  std::printf("| sum | | %.1f | %.1f |\n", total_f, total_b);
}

// The work around the network per sample: drawing a decalibrated sample (the paper's filter
// included), filling the input tensors, re-projecting for the fine stage.
void ProfileSamples() {
  const radcam::CameraModel camera = radcam::CameraModel::FromFocalLength(25, 5.86, 1920, 1200);
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  std::vector<Eigen::Vector3d> points;
  radcam::Rng rng(3);
  for (int i = 0; i < 27; ++i)
    points.emplace_back(rng.Uniform(50, 200), rng.Uniform(-5, 5), rng.Uniform(-1, 1));
  const rt::SampleOptions so;
  const rt::SampleBuilder builder(so);
  const int n = 2000;
  auto t = Clock::now();
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    radcam::Rng r(radcam::Rng::DeriveSeed(5, i));
    kept += builder.Build(cv::Mat(), camera, H, points, r).has_value();
  }
  const double build_us = 1e6 * Seconds(t) / n;
  t = Clock::now();
  for (int i = 0; i < n; ++i) rt::RadarImage(camera.Rescaled(kW, kH), H, points);
  const double reproject_us = 1e6 * Seconds(t) / n;
  std::printf(
      "\nper sample: building (decalibration draws + radar image) %.0f us (%d of %d kept), "
      "re-projection %.0f us\n",
      build_us, kept, n, reproject_us);
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20;
  const bool profile = argc > 3 && std::strcmp(argv[3], "--profile") == 0;
  torch::set_num_threads(threads);
  if (!std::getenv("RADCAM_DEFAULT_MALLOC")) radcam::KeepFreedMemoryForReuse();

  const double peak = SgemmGflops();
  rt::CalibNet counting;
  const double train_gflop = 3 * 2 * ForwardMacs(counting) / 1e9;  // forward + 2 backward
  std::printf("radcam (libtorch %s, %d threads, batch %d, %dx%d)\n", TORCH_VERSION, threads, kBatch,
              kW, kH);
  std::printf("  SGEMM peak (2048^3, torch::mm): %.0f GFLOP/s; a training sample is %.2f GFLOP\n",
              peak, train_gflop);
  const fs::path model = WriteModel();
  double reference_rate = 0, reference_ms = 0;
  for (const Path& path : kPaths) {
    const TrainTiming t = TimeTraining(path.compute, steps);
    const double inference_ms = TimeInference(model, path.compute, threads);
    if (!path.compute.fast_paths) reference_rate = t.samples_per_s, reference_ms = inference_ms;
    std::printf(
        "  %-15s training %6.1f samples/s (%.2fx; %.0f GFLOP/s, %.0f%% of SGEMM peak; forward "
        "%.0f, backward %.0f, Adam %.0f ms per batch); inference %.1f ms per frame (%.2fx)\n",
        path.name, t.samples_per_s, t.samples_per_s / reference_rate, t.samples_per_s * train_gflop,
        100 * t.samples_per_s * train_gflop / peak, t.forward_ms, t.backward_ms, t.step_ms,
        inference_ms, reference_ms / inference_ms);
  }
  fs::remove_all(model);
  if (profile) {
    ProfileLayers({false, rt::Precision::kFloat32});
    ProfileLayers({true, rt::Precision::kFloat32});
    ProfileSamples();
  }

  const std::string script = std::string(RADCAM_BENCH_DIR) + "/pytorch_baseline.py";
  const std::string command = "/usr/bin/python3 " + script + " --threads " +
                              std::to_string(threads) + " --steps " + std::to_string(steps) +
                              " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  double py_train = 0, py_infer = 0;
  char line[512];
  std::string output;
  while (pipe && std::fgets(line, sizeof(line), pipe)) {
    output += line;
    std::sscanf(line, "train_samples_per_s %lf", &py_train);
    std::sscanf(line, "inference_ms %lf", &py_infer);
  }
  const int rc = pipe ? ::pclose(pipe) : -1;
  if (rc != 0 || py_train <= 0) {
    std::printf(
        "Python PyTorch baseline did not run (install python3-torch: ./run bench installs "
        "it):\n%s\n",
        output.c_str());
    return 0;
  }
  std::printf(
      "Python PyTorch (same network, nn.Conv2d with groups for the depthwise convolutions, fp32, "
      "NCHW)\n");
  std::printf("  training %.1f samples/s, inference %.1f ms per frame\n", py_train, py_infer);
  return 0;
}
