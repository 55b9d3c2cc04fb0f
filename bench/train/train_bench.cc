// Training throughput and inference latency of radcam's network, against the identical network
// in Python PyTorch (Debian's python3-torch, same threads, same batch) measured in the same run.
//   radcam_bench_train [THREADS] [STEPS]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "radcam/core/projection.h"
#include "radcam/core/rotation.h"
#include "radcam/train/cascade.h"
#include "radcam/train/network.h"
#include "radcam/train/sample.h"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20;
  const int batch = 16;
  torch::set_num_threads(threads);
  if (!std::getenv("RADCAM_DEFAULT_MALLOC")) radcam::train::KeepFreedMemoryForReuse();
  torch::manual_seed(1);
  radcam::train::CalibNet net;
  net->Initialise(1);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(0.002));
  const torch::Tensor rgb = torch::randn({batch, 3, 150, 240}),
                      radar = torch::rand({batch, 1, 150, 240});
  const torch::Tensor q = torch::randn({batch, 4});
  net->train();
  double forward_s = 0, backward_s = 0;
  Clock::time_point t0;
  for (int step = 0; step < steps + 2; ++step) {
    if (step == 2) t0 = Clock::now(), forward_s = backward_s = 0;
    const auto a = Clock::now();
    adam.zero_grad();
    const torch::Tensor loss = radcam::train::EuclideanLoss(net->forward(rgb, radar), q);
    const auto b = Clock::now();
    loss.backward();
    adam.step();
    forward_s += std::chrono::duration<double>(b - a).count();
    backward_s += std::chrono::duration<double>(Clock::now() - b).count();
  }
  const double train_rate =
      steps * batch / std::chrono::duration<double>(Clock::now() - t0).count();

  // Inference per frame: coarse, re-projection of 20 detections, fine; batch 1.
  radcam::train::CalibNet coarse, fine;
  coarse->eval();
  fine->eval();
  const radcam::CameraModel camera =
      radcam::CameraModel::FromFocalLength(25, 5.86, 1920, 1200).Rescaled(240, 150);
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  std::vector<Eigen::Vector3d> points;
  radcam::Rng rng(3);
  for (int i = 0; i < 20; ++i)
    points.emplace_back(rng.Uniform(50, 200), rng.Uniform(-5, 5), rng.Uniform(-1, 1));
  const torch::Tensor image = torch::randn({1, 3, 150, 240}),
                      radar1 = torch::rand({1, 1, 150, 240});
  torch::NoGradGuard no_grad;
  const int runs = 20;
  for (int i = 0; i < runs + 2; ++i) {
    if (i == 2) t0 = Clock::now();
    const torch::Tensor qc = coarse->forward(image, radar1).to(torch::kDouble);
    const Eigen::Quaterniond q_hat(qc[0][0].item<double>(), qc[0][1].item<double>(),
                                   qc[0][2].item<double>(), qc[0][3].item<double>());
    cv::Mat reprojected =
        radcam::train::RadarImage(camera, radcam::train::ApplyCorrection(q_hat, H), points);
    const torch::Tensor r = torch::from_blob(reprojected.ptr<float>(), {1, 1, 150, 240}).clone();
    fine->forward(image, r);
  }
  const double inference_ms = 1e3 * std::chrono::duration<double>(Clock::now() - t0).count() / runs;

  std::printf("radcam (libtorch %s, %d threads, batch %d)\n", TORCH_VERSION, threads, batch);
  std::printf(
      "  training     %.1f samples/s (forward %.0f ms, backward + Adam %.0f ms per batch)\n",
      train_rate, 1e3 * forward_s / steps, 1e3 * backward_s / steps);
  std::printf("  inference    %.1f ms per frame (coarse + re-projection + fine, batch 1)\n",
              inference_ms);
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
      "Python PyTorch (same network, nn.Conv2d with groups for the depthwise convolutions)\n");
  std::printf("  training     %.1f samples/s\n  inference    %.1f ms per frame\n", py_train,
              py_infer);
  std::printf("radcam / Python: training %.2fx, inference %.2fx faster\n", train_rate / py_train,
              py_infer / inference_ms);
  return 0;
}
