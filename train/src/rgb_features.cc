#include "rgb_features.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "feature_cache.h"
#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "tensors.h"

namespace radcam::train {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
namespace {

double PhysicalMemoryBytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

// The bytes of one frame's cached RGB features: they keep the stream's output type, bf16 under
// the fast paths' bf16 autocast, fp32 otherwise.
double FeatureBytesPerFrame(const CalibNet& net) {
  const bool bf16 = net->compute().fast_paths && net->compute().precision == Precision::kBFloat16;
  return static_cast<double>(net->RgbFeatureSize()) * (bf16 ? 2 : 4);
}

}  // namespace

torch::Tensor RgbFeaturesOf(CalibNet& net, const std::vector<Frame>& frames, const Normalisation& n,
                            const torch::Device& device, const FramesDone& progress) {
  torch::NoGradGuard no_grad;
  const bool was_training = net->backbone->is_training();
  net->backbone->eval();
  net->mlpconv->eval();
  const int H = frames.front().image.rows, W = frames.front().image.cols;
  torch::Tensor out;
  const std::size_t batch = 32;
  for (std::size_t b = 0; b < frames.size(); b += batch) {
    const std::size_t e = std::min(frames.size(), b + batch);
    torch::Tensor rgb = EmptyImageBatch(static_cast<long>(e - b), H, W, net->compute().fast_paths);
    for (std::size_t i = b; i < e; ++i) FillImage(frames[i].image, n, rgb[i - b]);
    const torch::Tensor f = net->RgbFeatures(rgb.to(device)).to(torch::kCPU);
    if (!out.defined())
      out = torch::empty({static_cast<long>(frames.size()), f.size(1)}, f.options());
    out.slice(0, b, e).copy_(f);
    progress(e);
  }
  net->backbone->train(was_training);
  net->mlpconv->train(was_training);
  return out;
}

bool FeaturesFit(std::size_t frames, const CalibNet& net) {
  return static_cast<double>(frames) * FeatureBytesPerFrame(net) <= 0.25 * PhysicalMemoryBytes();
}

void CheckFeaturesFit(std::size_t frames, const CalibNet& net) {
  if (FeaturesFit(frames, net)) return;
  throw Error("train.freeze_rgb_after_epochs: the RGB features of " + std::to_string(frames) +
              " frames need " + FormatNumber(frames * FeatureBytesPerFrame(net) * 1e-9) +
              " GB, more than a quarter of this machine's " +
              FormatNumber(PhysicalMemoryBytes() / 1e9) + " GB; train end to end (0)");
}

void RemoveFeatureFiles(const fs::path& model, const std::function<void(const std::string&)>& log) {
  std::uintmax_t bytes = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(model, ec)) {
    if (!entry.is_directory()) continue;
    for (const char* name : {kFeatureFile, kFixedFeatureFile}) {
      const fs::path file = entry.path() / name;
      const auto size = fs::file_size(file, ec);
      if (!ec && fs::remove(file, ec)) bytes += size;
    }
  }
  if (bytes == 0) return;
  char size[32];
  std::snprintf(size, sizeof(size), bytes >= 1e9 ? "%.1f GB" : "%.0f MB",
                bytes / (bytes >= 1e9 ? 1e9 : 1e6));
  log("removed the cached RGB features kept for a resumed run (" + std::string(size) + ")");
}

std::uint64_t StreamKey(CalibNet& net) {
  return FeatureKey()
      .Add(*net->backbone)
      .Add(*net->mlpconv)
      .Add(static_cast<std::uint64_t>(net->compute().fast_paths))
      .Add(static_cast<std::uint64_t>(net->compute().precision))
      .value();
}

std::uint64_t FeaturesKey(std::uint64_t stream_key,
                          const std::vector<const std::vector<Frame>*>& sets,
                          const Normalisation& n) {
  FeatureKey key;
  key.Add(stream_key);
  for (int c = 0; c < 3; ++c) key.Add(n.mean[c]).Add(n.stddev[c]);
  for (const auto* frames : sets) {
    key.Add(static_cast<std::uint64_t>(frames->size()));
    for (const Frame& f : *frames) {
      key.Add(static_cast<std::uint64_t>(f.image.rows))
          .Add(static_cast<std::uint64_t>(f.image.cols));
      for (int r = 0; r < f.image.rows; ++r)
        key.Add(f.image.ptr(r), f.image.cols * f.image.elemSize());
    }
  }
  return key.value();
}

std::string CachedFeatures(const fs::path& file, std::uint64_t key, bool writer,
                           std::vector<torch::Tensor*> out,
                           const std::function<std::vector<torch::Tensor>()>& compute,
                           const std::string& stage,
                           const std::function<void(const std::string&)>& log) {
  const auto t0 = Clock::now();
  const auto done = [&](const std::string& how) {
    double bytes = 0;
    for (const torch::Tensor* t : out) bytes += t->nbytes();
    char figures[64];
    std::snprintf(figures, sizeof(figures), "%.0f MB, %.1f s, ", bytes / 1e6,
                  std::chrono::duration<double>(Clock::now() - t0).count());
    return figures + how;
  };
  std::string why;
  std::vector<torch::Tensor> t = ReadFeatureFile(file, key, &why);
  if (t.size() == out.size()) {
    for (std::size_t i = 0; i < t.size(); ++i) *out[i] = std::move(t[i]);
    return done("read from " + file.string());
  }
  if (!why.empty()) log(stage + ": " + why + ": computing them again");
  t = compute();
  for (std::size_t i = 0; i < t.size(); ++i) *out[i] = t[i];
  if (!writer) return done("computed");
  try {
    WriteFeatureFile(file, key, t);
  } catch (const Error& e) {
    log(stage + ": " + e.what() + "; a resumed run will compute them again");
    return done("computed");
  }
  return done("computed, kept in " + file.string() + " until training ends");
}

std::string FreezeRgbStream(CalibNet& net, const StageContext& c, RgbSource* train, RgbSource* val,
                            const std::string& stage, const fs::path& cache,
                            const std::function<void(const std::string&)>& log) {
  for (auto* stream : {&net->backbone, &net->mlpconv}) {
    for (auto& p : (*stream)->parameters()) {
      p.requires_grad_(false);
      p.mutable_grad() = torch::Tensor();
    }
  }
  const std::size_t n_train = train->frames->size();
  train->stream_key = val->stream_key = StreamKey(net);
  const std::string how = CachedFeatures(
      cache, FeaturesKey(train->stream_key, {train->frames, val->frames}, c.norm), c.writer(),
      {&train->features, &val->features},
      [&] {
        const auto progress =
            FramesProgress(stage + ": caching the RGB stream's features",
                           n_train + val->frames->size(), c.o.progress_interval_s, log);
        torch::Tensor t = RgbFeaturesOf(net, *train->frames, c.norm, c.device, progress);
        torch::Tensor v = RgbFeaturesOf(net, *val->frames, c.norm, c.device,
                                        [&](std::size_t done) { progress(n_train + done); });
        return std::vector<torch::Tensor>{t, v};
      },
      stage, log);
  return "RGB stream frozen after epoch " + std::to_string(c.o.freeze_rgb_after_epochs) +
         "; its features of " + std::to_string(n_train + val->frames->size()) + " frames cached (" +
         how + ")";
}

}  // namespace radcam::train
