#include "radcam/train/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "feature_cache.h"
#include "process_group.h"
#include "radcam/core/config.h"
#include "radcam/core/csv.h"
#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/rigid.h"
#include "radcam/core/rotation.h"
#include "radcam/train/cascade.h"
#include "radcam/train/model.h"
#include "radcam/train/network.h"
#include "tensors.h"

namespace radcam::train {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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
                                             std::vector<Eigen::Vector3d>* storage) {
  if (it.kept.empty()) return f.points;
  storage->clear();
  for (int i : it.kept) storage->push_back(f.points[i]);
  return *storage;
}

// Each detection of `points` kept with probability 1 - q, q ~ U(0, dropout): their indices.
std::vector<int> DropDetections(std::size_t points, double dropout, Rng& rng) {
  const double q = rng.Uniform(0, dropout);
  std::vector<int> kept;
  for (std::size_t i = 0; i < points; ++i) {
    if (rng.Uniform01() >= q) kept.push_back(static_cast<int>(i));
  }
  return kept;
}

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
                              const CameraTurns& turns = {}) {
  const Dataset d = Dataset::Open(folders);
  if (d.frames().empty()) throw Error("dataset " + folders.front() + " has no frames");
  std::vector<Frame> frames(d.frames().size());
  std::vector<std::exception_ptr> errors(std::max(1, threads));
  auto work = [&](int t) {
    try {
      for (std::size_t i = t; i < frames.size(); i += errors.size()) {
        const FrameEntry& e = d.frames()[i];
        const RigRecord& rig = d.rig(e.rig_id);
        Frame& f = frames[i];
        f.camera = rig.camera.Model();
        f.H_gt = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
        const cv::Mat image = d.ReadImage(e);
        cv::resize(image, f.image, cv::Size(so.width_px, so.height_px), 0, 0,
                   image.cols >= so.width_px ? cv::INTER_AREA : cv::INTER_LINEAR);
        for (const RadarRecord& r : d.ReadRadar(e)) f.points.push_back(r.position_m);
        if (turns.any()) {
          Rng rng(DeriveSeed(turns.seed, Stream::kCameraTurns, i));
          const double* a = turns.turn_deg.data();
          const TiltPanRoll angles{rng.Uniform(-a[0], a[0]), rng.Uniform(-a[1], a[1]),
                                   rng.Uniform(-a[2], a[2])};
          try {
            f.H_gt =
                TurnCamera(angles, f.camera.Rescaled(so.width_px, so.height_px), f.H_gt, &f.image);
          } catch (const Error& err) {
            throw Error(e.folder + ": frame " + e.id + ": train.camera_turn_deg: " + err.what());
          }
        }
      }
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < errors.size(); ++t) pool.emplace_back(work, static_cast<int>(t));
  work(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  log("loaded " + std::to_string(frames.size()) + " frames from " + folders.front() +
      (folders.size() > 1 ? " and " + std::to_string(folders.size() - 1) + " more" : ""));
  return frames;
}

// The dataset D: samples_per_frame decalibrated samples per frame, each from its own seed, so the
// result does not depend on the thread count. `dropout`: TrainOptions::detection_dropout, drawn
// per sample from its own seed under `seed`.
std::vector<Item> BuildItems(const std::vector<Frame>& frames, const TrainOptions& o,
                             std::uint64_t seed, const std::string& what, double dropout = 0) {
  const SampleBuilder builder(o.sample);
  const int per = o.samples_per_frame;
  std::vector<std::optional<Item>> slots(frames.size() * per);
  const int threads = std::max(1, o.loader_threads + 1);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (std::size_t k = t; k < slots.size(); k += threads) {
        const Frame& f = frames[k / per];
        Rng rng(Rng::DeriveSeed(seed, k));
        Item it;
        it.frame = static_cast<int>(k / per);
        std::vector<Eigen::Vector3d> subset;
        if (dropout > 0) {
          Rng drop(DeriveSeed(seed, Stream::kDetectionDropout, k));
          it.kept = DropDetections(f.points.size(), dropout, drop);
          // None dropped: `kept` empty says all. All dropped: the filter refuses the subset, and
          // the sample keeps them all below, which an empty `kept` says too.
          if (it.kept.size() == f.points.size()) it.kept.clear();
        }
        auto s = builder.Build(cv::Mat(), f.camera, f.H_gt, PointsOf(f, it, &subset), rng);
        if (!s && !it.kept.empty()) {  // the same draws, with every detection
          it.kept.clear();
          Rng again(Rng::DeriveSeed(seed, k));
          s = builder.Build(cv::Mat(), f.camera, f.H_gt, f.points, again);
        }
        if (s) {
          it.radar = SparseRadar::From(s->radar);
          it.H = Decalibrate(s->decalibration, f.H_gt);
          it.label = s->label;
          it.projected = s->projected;
          slots[k] = std::move(it);
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  std::vector<Item> items;
  for (auto& s : slots) {
    if (s) items.push_back(std::move(*s));
  }
  if (items.empty()) {
    throw Error(what + ": no frame has " + std::to_string(o.sample.min_projected) +
                " detections in the image after any of " + std::to_string(o.sample.max_draws) +
                " decalibrations (the paper's filter); more traffic, a denser radar or a lower "
                "sample.min_projected would help");
  }
  return items;
}

// The samples' mean count of detections in the image.
double MeanProjected(const std::vector<Item>& items) {
  double detections = 0;
  for (const Item& it : items) detections += it.projected;
  return detections / std::max<std::size_t>(1, items.size());
}

// `per_detection`: TrainOptions::radar_per_detection, the reference the training samples' mean
// count of detections in the image.
Normalisation ComputeNormalisation(const std::vector<Frame>& frames, const std::vector<Item>& items,
                                   bool per_detection) {
  Normalisation n;
  double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  double count = 0;
  for (const Frame& f : frames) {
    cv::Scalar mean, stddev;
    cv::meanStdDev(f.image, mean, stddev);
    for (int c = 0; c < 3; ++c) {
      const double m = mean[c] / 255.0, s = stddev[c] / 255.0;
      sum[c] += m;
      sq[c] += s * s + m * m;
    }
    ++count;
  }
  for (int c = 0; c < 3; ++c) {
    n.mean[c] = sum[c] / count;
    n.stddev[c] = std::max(1e-3, std::sqrt(std::max(0.0, sq[c] / count - n.mean[c] * n.mean[c])));
  }
  double inv_depth = 0, cells = 0;
  for (const Item& it : items) {
    for (const auto& cell : it.radar.cells) {
      if (cell.second > 0) inv_depth += cell.second, cells += 1;
    }
  }
  n.radar_scale = cells > 0 && inv_depth > 0 ? cells / inv_depth : 1.0;  // nonzero cells ~ 1
  if (per_detection) n.radar_reference_detections = MeanProjected(items);
  return n;
}

struct Batch {
  torch::Tensor rgb, radar, label;
};

// The RGB input of a batch: the frames' images, or, with the RGB stream frozen, its cached
// output per frame (features: frames x RgbFeatures size).
struct RgbSource {
  const std::vector<Frame>* frames = nullptr;
  torch::Tensor features;
  bool channels_last = false;
  std::uint64_t stream_key = 0;  // StreamKey of the stream the features came from
};

Batch MakeBatch(const RgbSource& rgb, const std::vector<Item>& items, const std::vector<int>& index,
                std::size_t begin, std::size_t end, const Normalisation& n) {
  const int B = static_cast<int>(end - begin);
  const int H = items[index[begin]].radar.height, W = items[index[begin]].radar.width;
  Batch b;
  const bool cached = rgb.features.defined();
  if (!cached) b.rgb = EmptyImageBatch(B, H, W, rgb.channels_last);
  b.radar = torch::empty({B, 1, H, W});
  b.label = torch::empty({B, 4});
  std::vector<int64_t> frame_ids;
  for (int k = 0; k < B; ++k) {
    const Item& it = items[index[begin + k]];
    if (cached) {
      frame_ids.push_back(it.frame);
    } else {
      FillImage((*rgb.frames)[it.frame].image, n, b.rgb[k]);
    }
    it.radar.Fill(n.RadarFactor(it.projected), b.radar[k]);
    const Eigen::Quaterniond q = CanonicalQuaternion(it.label);
    b.label[k] = torch::tensor({static_cast<float>(q.w()), static_cast<float>(q.x()),
                                static_cast<float>(q.y()), static_cast<float>(q.z())});
  }
  if (cached) b.rgb = rgb.features.index_select(0, torch::tensor(frame_ids));
  return b;
}

// Batches of one epoch, assembled on a loader thread while the network trains on the last one.
class Loader {
 public:
  Loader(const RgbSource& rgb, const std::vector<Item>& items, std::vector<int> order, int batch,
         const Normalisation& n)
      : thread_([this, rgb, &items, order = std::move(order), batch, n] {
          for (std::size_t b = 0; b < order.size(); b += batch) {
            Batch next = MakeBatch(rgb, items, order, b, std::min(order.size(), b + batch), n);
            std::unique_lock<std::mutex> lock(mutex_);
            space_.wait(lock, [this] { return queue_.size() < 3 || stop_; });
            if (stop_) return;
            queue_.push_back(std::move(next));
            ready_.notify_one();
          }
          std::lock_guard<std::mutex> lock(mutex_);
          done_ = true;
          ready_.notify_one();
        }) {}
  ~Loader() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      space_.notify_all();
    }
    thread_.join();
  }
  bool Next(Batch* out) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [this] { return !queue_.empty() || done_; });
    if (queue_.empty()) return false;
    *out = std::move(queue_.front());
    queue_.pop_front();
    space_.notify_one();
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Batch> queue_;
  bool done_ = false, stop_ = false;
  std::thread thread_;
};

struct EpochState {
  int epoch = 0;  // last completed
  double best_val_loss = 1e300;
  int best_epoch = 0;
  int bad_for_lr = 0, bad_for_stop = 0;
  double lr = 0;
  // Whether the divergence guard took the last epoch back, so that a resumed run does not take
  // it back (and cut the learning rate) a second time.
  bool last_epoch_taken_back = false;
  // A stage that starts from existing weights (--init-from, a fine stage from the coarse one):
  // their validation loss before epoch 1 (start.pt), the divergence guard's reference until an
  // epoch improves; 1e300 for a stage from fresh weights. Not part of the schedule.
  double start_val_loss = 1e300;
  // The lowest training loss of the epochs before the last one; not saved: a resumed run derives
  // it from the log, which older model folders have too.
  double lowest_train_loss = 1e300;
  template <class A>
  void Serialize(A* a) {
    a->Visit("epoch", &epoch);
    a->Visit("best_val_loss", &best_val_loss);
    a->Visit("best_epoch", &best_epoch);
    a->Visit("bad_for_lr", &bad_for_lr);
    a->Visit("bad_for_stop", &bad_for_stop);
    a->Visit("lr", &lr);
    a->Visit("last_epoch_taken_back", &last_epoch_taken_back);
    a->Visit("start_val_loss", &start_val_loss);
  }
};

struct Metrics {
  double loss = 0, tilt = 0, pan = 0, roll = 0, total = 0;
};

// What every phase of a stage reads.
struct StageContext {
  const TrainOptions& o;
  const Normalisation& norm;
  torch::Device device;
  ProcessGroup* group = nullptr;  // the other ranks of a distributed run; null: one process
  bool writer() const { return !group || group->rank() == 0; }  // rank 0 writes the files
};

torch::Tensor Loss(const TrainOptions& o, const torch::Tensor& pred, const torch::Tensor& label) {
  return o.loss == LossFunction::kGeodesic ? GeodesicLoss(pred, label, o.geodesic_alpha)
                                           : EuclideanLoss(pred, label, o.loss_axis_weights);
}

std::vector<Eigen::Quaterniond> Predict(CalibNet& net, const RgbSource& rgb,
                                        const std::vector<Item>& items, const Normalisation& n,
                                        int batch, const torch::Device& device) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<int> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<Eigen::Quaterniond> out;
  for (std::size_t b = 0; b < order.size(); b += batch) {
    const Batch x = MakeBatch(rgb, items, order, b, std::min(order.size(), b + batch), n);
    const torch::Tensor q =
        (rgb.features.defined() ? net->ForwardFromRgbFeatures(x.rgb.to(device), x.radar.to(device))
                                : net->forward(x.rgb.to(device), x.radar.to(device)))
            .to(torch::kCPU)
            .to(torch::kDouble);
    auto a = q.accessor<double, 2>();
    for (int k = 0; k < q.size(0); ++k) out.emplace_back(a[k][0], a[k][1], a[k][2], a[k][3]);
  }
  return out;
}

// The validation metrics. Distributed, each rank predicts its share of the samples (every
// size-th) and the sums are reduced, so every rank gets the same figures and the schedule and
// early stopping decide the same everywhere.
Metrics Evaluate(CalibNet& net, const RgbSource& rgb, const std::vector<Item>& all_items,
                 const StageContext& c) {
  const TrainOptions& o = c.o;
  std::vector<Item> share;
  if (c.group) {
    for (std::size_t i = c.group->rank(); i < all_items.size(); i += c.group->size())
      share.push_back(all_items[i]);
  }
  const std::vector<Item>& items = c.group ? share : all_items;
  const auto pred = Predict(net, rgb, items, c.norm, 64, c.device);
  Metrics m;
  torch::Tensor p = torch::empty({static_cast<long>(items.size()), 4}), l = torch::empty_like(p);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Eigen::Quaterniond q = CanonicalQuaternion(items[i].label);
    p[i] = torch::tensor({pred[i].w(), pred[i].x(), pred[i].y(), pred[i].z()}).to(torch::kFloat);
    l[i] = torch::tensor({q.w(), q.x(), q.y(), q.z()}).to(torch::kFloat);
    const double norm = pred[i].coeffs().norm();
    const Eigen::Matrix3d R_pred =
        norm > 1e-12 ? pred[i].normalized().toRotationMatrix() : Eigen::Matrix3d::Identity();
    const RotationError e = RotationErrorDeg(R_pred, q.toRotationMatrix());
    m.tilt += e.tilt_deg, m.pan += e.pan_deg, m.roll += e.roll_deg, m.total += e.total_deg;
  }
  double k = static_cast<double>(items.size());
  m.loss = items.empty() ? 0.0 : Loss(o, p, l).item<double>();
  if (c.group) {
    torch::Tensor sums = torch::tensor({m.loss * k, m.tilt, m.pan, m.roll, m.total, k},
                                       torch::TensorOptions().dtype(torch::kDouble));
    c.group->AllreduceSum(sums, "validation");
    const auto a = sums.accessor<double, 1>();
    k = a[5];
    m = Metrics{a[0] / k, a[1], a[2], a[3], a[4]};
  }
  m.tilt /= k, m.pan /= k, m.roll /= k, m.total /= k;
  return m;
}

// When a progress line is due: every `interval_s` seconds (0: never), none once the work is done
// (the step's own line follows); with the rate and the time left, counted from construction.
class ProgressClock {
 public:
  explicit ProgressClock(double interval_s)
      : interval_s_(interval_s), t0_(Clock::now()), last_(t0_) {}
  bool Due(std::size_t done, std::size_t total, double* per_s, double* left_s) {
    const auto now = Clock::now();
    if (interval_s_ <= 0 || done >= total ||
        std::chrono::duration<double>(now - last_).count() < interval_s_)
      return false;
    last_ = now;
    const double s = std::chrono::duration<double>(now - t0_).count();
    *per_s = done / std::max(1e-9, s);
    *left_s = s * (total - done) / done;
    return true;
  }

 private:
  double interval_s_;
  Clock::time_point t0_, last_;
};

using FramesDone = std::function<void(std::size_t)>;

// A pass over `all` frames that takes minutes (caching features) logs progress lines, as the
// epochs do (EpochProgress).
FramesDone FramesProgress(const std::string& what, std::size_t all, double interval_s,
                          const std::function<void(const std::string&)>& log) {
  return [what, all, &log, clock = ProgressClock(interval_s)](std::size_t done) mutable {
    double per_s = 0, left_s = 0;
    if (!clock.Due(done, all, &per_s, &left_s)) return;
    char line[96];
    std::snprintf(line, sizeof(line),
                  ": %zu of %zu frames (%.0f %%), %.0f frames/s, done in ~%.0f s", done, all,
                  100.0 * done / all, per_s, left_s);
    log(what + line);
  };
}

// The RGB stream's output for every frame, computed once (the stream in evaluation mode). Not
// under InferenceMode: the features feed layers that train and save their inputs for backward.
// `progress` gets the frames done after each batch.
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

double PhysicalMemoryBytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

// The bytes of one frame's cached RGB features: they keep the stream's output type, bf16 under
// the fast paths' bf16 autocast, fp32 otherwise.
double FeatureBytesPerFrame(const CalibNet& net) {
  const bool bf16 = net->compute().fast_paths && net->compute().precision == Precision::kBFloat16;
  return static_cast<double>(net->RgbFeatureSize()) * (bf16 ? 2 : 4);
}

// Whether caching the RGB features of `frames` frames stays within a quarter of the machine's
// memory.
bool FeaturesFit(std::size_t frames, const CalibNet& net) {
  return static_cast<double>(frames) * FeatureBytesPerFrame(net) <= 0.25 * PhysicalMemoryBytes();
}

// The feature caches in a stage's folder: its own frozen stream's, and its stream's as a fixed
// stage of later ones (folded batch norm, so other numbers). Kept while a run may resume.
constexpr const char* kFeatureFile = "rgb_features.bin";
constexpr const char* kFixedFeatureFile = "rgb_features_fixed.bin";

// A finished run resumes only when given more epochs or stages, and would not want gigabytes of
// features kept for that in every model folder it leaves.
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

// The weights (and running statistics) of the RGB stream and the paths it runs on: what its
// output depends on besides the frames.
std::uint64_t StreamKey(CalibNet& net) {
  return FeatureKey()
      .Add(*net->backbone)
      .Add(*net->mlpconv)
      .Add(static_cast<std::uint64_t>(net->compute().fast_paths))
      .Add(static_cast<std::uint64_t>(net->compute().precision))
      .value();
}

// What the cached features of `sets` (their images as the network sees them, standardised by
// `n`) depend on: ~3 s for the 39,700 frames of the perspectives set, against 13 min to compute.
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

// The features of `sets` read from `file` where it holds them (`key`), else computed by
// `compute` and, by the writing rank, kept there for a resumed run (a failure to keep them is
// logged, not fatal). Returns their size, the time taken and how they came, for the log line.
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

template <class T>
void SaveAtomically(T& object, const fs::path& path) {
  const fs::path tmp = path.string() + ".tmp";
  torch::save(object, tmp.string());
  fs::rename(tmp, path);
}

// The learning curves of the stages as a PNG: train and validation loss against epoch.
void PlotCurves(const fs::path& model, int fine_stages) {
  const int W = 720, H = 300, pad = 45;
  cv::Mat img(H, W * 1, CV_8UC3, cv::Scalar(255, 255, 255));
  struct Series {
    std::vector<double> train, val;
    std::string name;
  };
  std::vector<Series> all;
  for (int k = 0; k <= fine_stages; ++k) {
    const std::string stage = StageName(k);
    const fs::path csv = model / stage / "log.csv";
    if (!fs::exists(csv)) continue;
    const CsvTable t = CsvTable::Read(csv.string());
    Series s;
    s.name = stage;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      s.train.push_back(t.Number(r, t.Column("train_loss")));
      s.val.push_back(t.Number(r, t.Column("val_loss")));
    }
    all.push_back(s);
  }
  double max_y = 1e-9;
  std::size_t max_x = 1;
  for (const auto& s : all) {
    for (double v : s.train) max_y = std::max(max_y, v);
    for (double v : s.val) max_y = std::max(max_y, v);
    max_x = std::max(max_x, s.train.size());
  }
  cv::rectangle(img, {pad, 10}, {W - 10, H - pad}, cv::Scalar(0, 0, 0), 1);
  auto point = [&](std::size_t i, double v) {
    return cv::Point(pad + static_cast<int>((W - 10 - pad) * (i + 1.0) / max_x),
                     H - pad - static_cast<int>((H - pad - 10) * v / max_y));
  };
  const cv::Scalar colours[4][2] = {{{200, 120, 30}, {30, 120, 200}},
                                    {{40, 160, 40}, {40, 40, 200}},
                                    {{160, 40, 160}, {20, 150, 150}},
                                    {{90, 90, 90}, {0, 0, 0}}};
  for (std::size_t k = 0; k < all.size() && k < 4; ++k) {
    for (int which = 0; which < 2; ++which) {
      const auto& v = which == 0 ? all[k].train : all[k].val;
      for (std::size_t i = 1; i < v.size(); ++i) {
        cv::line(img, point(i - 1, v[i - 1]), point(i, v[i]), colours[k][which], 2, cv::LINE_AA);
      }
      cv::putText(img, all[k].name + (which == 0 ? " train" : " validation"),
                  {W - 220, 30 + 18 * static_cast<int>(2 * k + which)}, cv::FONT_HERSHEY_SIMPLEX,
                  0.45, colours[k][which], 1, cv::LINE_AA);
    }
  }
  cv::putText(
      img,
      "loss (0 .. " + FormatNumber(max_y) + ") against epoch (1 .. " + std::to_string(max_x) + ")",
      {pad, H - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  WriteFileAtomically((model / "learning_curves.png").string(),
                      std::string(png.begin(), png.end()));
}

// Training samples of one epoch (the epoch counts from 1).
using ItemSource = std::function<std::vector<Item>(int epoch)>;

void SetLearningRate(torch::optim::Adam& adam, double lr) {
  for (auto& group : adam.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
}

// The log rows of the completed epochs (a crash may have logged one more).
std::vector<std::string> CompletedLogRows(const fs::path& log_file, int epochs) {
  std::vector<std::string> rows;
  const CsvTable t = CsvTable::Read(log_file.string());
  for (std::size_t r = 0; r < t.rows() && static_cast<int>(r) < epochs; ++r) {
    std::string row;
    for (std::size_t c = 0; c < t.header().size(); ++c)
      row += (c ? "," : "") + t.Text(r, static_cast<int>(c));
    rows.push_back(row);
  }
  return rows;
}

// Epoch e's order of the training samples, from its own seed (a resumed run sees the same).
std::vector<int> ShuffledOrder(std::size_t n, std::uint64_t seed, int epoch) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng shuffle(DeriveSeed(seed, Stream::kShuffle, epoch));
  for (std::size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[shuffle.NextU64() % i]);
  return order;
}

void CheckFeaturesFit(std::size_t frames, const CalibNet& net) {
  if (FeaturesFit(frames, net)) return;
  throw Error("train.freeze_rgb_after_epochs: the RGB features of " + std::to_string(frames) +
              " frames need " + FormatNumber(frames * FeatureBytesPerFrame(net) * 1e-9) +
              " GB, more than a quarter of this machine's " +
              FormatNumber(PhysicalMemoryBytes() / 1e9) + " GB; train end to end (0)");
}

// Freezes the RGB stream: no gradients (an undefined grad makes Adam skip the parameter; a zero
// one would still move it by its momentum), running statistics fixed, features computed once.
// Returns the log line. The caching is a forward pass over every frame (minutes where an epoch
// takes half an hour), so it logs progress lines as the epochs do.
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

// Rank 0's weights and running statistics into every rank (DDP's start; before validation too,
// so that every rank validates, and rank 0 saves, the same network).
void SyncFromRankZero(CalibNet& net, const StageContext& c, bool with_parameters) {
  if (!c.group) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> tensors;
  if (with_parameters) tensors = net->parameters();
  for (const auto& b : net->buffers()) tensors.push_back(b);
  c.group->Broadcast(tensors, with_parameters ? "the broadcast of rank 0's weights"
                                              : "the broadcast of rank 0's batch-norm statistics");
}

// Replicas that take the same averaged gradients stay bit-identical; a difference means they
// trained on different data or code, and every figure after it would be wrong.
void CheckReplicasAgree(CalibNet& net, const StageContext& c, int epoch) {
  if (!c.group) return;
  torch::NoGradGuard no_grad;
  double sum = 0;
  for (const auto& p : net->parameters()) sum += p.to(torch::kDouble).sum().item<double>();
  torch::Tensor lo = torch::tensor({sum}, torch::TensorOptions().dtype(torch::kDouble));
  torch::Tensor hi = lo.clone();
  c.group->AllreduceMin(lo, "the replica check");
  c.group->AllreduceMax(hi, "the replica check");
  if (lo.item<double>() != hi.item<double>()) {
    throw Error("distributed training: the ranks' weights differ after epoch " +
                std::to_string(epoch) + " (checksums " + FormatNumber(lo.item<double>()) + " .. " +
                FormatNumber(hi.item<double>()) +
                "); every rank must run the same radcam on the same data and config");
  }
}

// Called after each batch with the samples done and in all (this rank's) and the mean training
// loss so far.
using BatchProgress = std::function<void(std::size_t, std::size_t, double)>;

// One pass over the samples in `order` (distributed: this rank's share of it, gradients averaged
// over the ranks every step); the mean training loss over all ranks.
double TrainEpoch(CalibNet& net, torch::optim::Adam& adam, const StageContext& c,
                  const RgbSource& rgb, const std::vector<Item>& items, std::vector<int> order,
                  const BatchProgress& progress) {
  if (c.group) order = RankShare(order, c.group->rank(), c.group->size());
  const bool frozen = rgb.features.defined();
  net->train();
  if (frozen) {
    net->backbone->eval();
    net->mlpconv->eval();
  }
  double loss_sum = 0;
  long batches = 0;
  std::size_t done = 0;
  const std::size_t total = order.size();
  Loader loader(rgb, items, std::move(order), c.o.batch_size, c.norm);
  Batch b;
  while (loader.Next(&b)) {
    adam.zero_grad();
    const torch::Tensor x = b.rgb.to(c.device), radar = b.radar.to(c.device);
    const torch::Tensor pred =
        frozen ? net->ForwardFromRgbFeatures(x, radar) : net->forward(x, radar);
    const torch::Tensor loss = Loss(c.o, pred, b.label.to(c.device));
    loss.backward();
    if (c.group) {
      std::vector<torch::Tensor> grads;
      for (auto& p : net->parameters()) {
        if (p.grad().defined()) grads.push_back(p.mutable_grad());
      }
      c.group->AllreduceMean(grads, "the gradient all-reduce");
    }
    adam.step();
    loss_sum += loss.item<double>();
    ++batches;
    done += static_cast<std::size_t>(b.label.size(0));
    progress(done, total, loss_sum / batches);
  }
  if (c.group) {
    torch::Tensor t = torch::tensor({loss_sum, static_cast<double>(batches)},
                                    torch::TensorOptions().dtype(torch::kDouble));
    c.group->AllreduceSum(t, "the training loss");
    loss_sum = t[0].item<double>();
    batches = static_cast<long>(t[1].item<double>());
  }
  return loss_sum / std::max(1L, batches);
}

// Reduce-on-plateau and early-stopping bookkeeping after an epoch's validation; true when the
// epoch is the best so far.
bool UpdateSchedule(const TrainOptions& o, double val_loss, int epoch, EpochState* state,
                    torch::optim::Adam& adam) {
  if (val_loss < state->best_val_loss - 1e-9) {
    state->best_val_loss = val_loss;
    state->best_epoch = epoch;
    state->bad_for_lr = state->bad_for_stop = 0;
    return true;
  }
  ++state->bad_for_stop;
  if (++state->bad_for_lr >= o.lr_patience_epochs) {
    state->lr *= o.lr_factor;
    state->bad_for_lr = 0;
    SetLearningRate(adam, state->lr);
  }
  return false;
}

// One epoch's figures, as the stage's log.csv row and its progress line.
struct EpochResult {
  int epoch = 0;
  double train_loss = 0;
  Metrics val;
  double lr = 0, seconds = 0, train_seconds = 0;
  std::size_t samples = 0;

  std::string LogRow() const {
    char row[256];
    std::snprintf(row, sizeof(row), "%d,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.6g,%.2f", epoch, train_loss,
                  val.loss, val.tilt, val.pan, val.roll, val.total, lr, seconds);
    return row;
  }
  std::string LogLine(const std::string& stage, int epochs, double eta_s) const {
    char line[256];
    std::snprintf(line, sizeof(line),
                  "%s epoch %d/%d: train loss %.4f, val loss %.4f, val error tilt %.2f pan %.2f "
                  "roll %.2f total %.2f deg, lr %.2g, %.1f s (%.0f samples/s), ETA <= %.0f s",
                  stage.c_str(), epoch, epochs, train_loss, val.loss, val.tilt, val.pan, val.roll,
                  val.total, lr, seconds, samples / std::max(1e-9, train_seconds), eta_s);
    return line;
  }
};

// Why the epoch just trained is a divergence, or "" where it is not: its validation loss exceeds
// divergence_factor times the best, or its training loss training_divergence_factor times the
// lowest of the epochs before it while the validation did not improve. The second catches a spike
// inside the epoch that Adam climbed back from only part of the way before the validation (the
// perspectives fine stage: training 0.027 -> 0.93, validation 1.4x the best); an epoch that
// improved the validation is never taken back.
std::string Divergence(const TrainOptions& o, const EpochState& s, double val_loss,
                       double train_loss) {
  char why[160];
  if (s.best_epoch == 0) {
    // Nothing better than the start yet: only a stage that started from existing weights has a
    // reference, their own validation loss (a fine stage diverging in its first epoch).
    if (o.divergence_factor > 0 && s.start_val_loss < 1e300 &&
        val_loss > o.divergence_factor * s.start_val_loss) {
      std::snprintf(why, sizeof(why),
                    "validation loss %.4f > %g x that of the weights it started from, %.4f",
                    val_loss, o.divergence_factor, s.start_val_loss);
      return why;
    }
    return "";
  }
  if (o.divergence_factor > 0 && val_loss > o.divergence_factor * s.best_val_loss) {
    std::snprintf(why, sizeof(why), "validation loss %.4f > %g x the best, %.4f at epoch %d",
                  val_loss, o.divergence_factor, s.best_val_loss, s.best_epoch);
    return why;
  }
  if (o.training_divergence_factor > 0 &&
      train_loss > o.training_divergence_factor * s.lowest_train_loss &&
      val_loss >= s.best_val_loss) {
    std::snprintf(why, sizeof(why),
                  "training loss %.4f > %g x the lowest before it, %.4f; validation not improved",
                  train_loss, o.training_divergence_factor, s.lowest_train_loss);
    return why;
  }
  return "";
}

// After a divergence: the best epoch's weights and optimiser state (a fresh optimiser where a
// checkpoint before best_optimizer.pt existed has none), the learning rate reduced. Returns the
// log line.
std::string RollBack(CalibNet& net, torch::optim::Adam& adam, const fs::path& dir,
                     const StageContext& c, const std::string& why, EpochState* state) {
  // Before any improvement, back to the weights the stage started from.
  const bool to_start = state->best_epoch == 0;
  LoadCheckpoint(net, (dir / (to_start ? "start.pt" : "best.pt")).string());
  net->to(c.device);
  net->SetCompute(c.o.compute);
  const bool have_optimizer = !to_start && fs::exists(dir / "best_optimizer.pt");
  if (have_optimizer) {
    LoadCheckpoint(adam, (dir / "best_optimizer.pt").string());
  } else {
    adam.state().clear();  // Adam starts its moments afresh
  }
  state->lr *= c.o.lr_factor;
  state->bad_for_lr = 0;
  SetLearningRate(adam, state->lr);
  char line[400];
  std::snprintf(line, sizeof(line),
                "epoch %d diverged (%s): back to %s weights and %s, learning rate %.2g",
                state->epoch, why.c_str(),
                to_start ? "the stage's starting"
                         : ("epoch " + std::to_string(state->best_epoch) + "'s").c_str(),
                have_optimizer ? "optimiser state" : "a fresh optimiser", state->lr);
  return line;
}

// Resuming: the state, weights and optimiser of the last completed epoch, and the log rows up
// to it; a run stopped after a divergence it did not take back (the guard off, or a model folder
// from before it) goes back to its best epoch now.
std::vector<std::string> ResumeStage(CalibNet& net, torch::optim::Adam& adam, const fs::path& dir,
                                     const StageContext& c, EpochState* state,
                                     const std::function<void(const std::string&)>& log) {
  ConfigDocument::FromFile((dir / "state.yaml").string()).Read(state);
  LoadCheckpoint(net, (dir / "last.pt").string());
  LoadCheckpoint(adam, (dir / "optimizer.pt").string());
  net->to(c.device);
  net->SetCompute(c.o.compute);
  std::vector<std::string> rows = CompletedLogRows(dir / "log.csv", state->epoch);
  log("resuming after epoch " + std::to_string(state->epoch));
  if (rows.empty()) return rows;
  const CsvTable t = CsvTable::Read((dir / "log.csv").string());
  const std::size_t last = rows.size() - 1;
  for (std::size_t r = 0; r < last; ++r)
    state->lowest_train_loss =
        std::min(state->lowest_train_loss, t.Number(r, t.Column("train_loss")));
  const std::string why = Divergence(c.o, *state, t.Number(last, t.Column("val_loss")),
                                     t.Number(last, t.Column("train_loss")));
  state->lowest_train_loss =
      std::min(state->lowest_train_loss, t.Number(last, t.Column("train_loss")));
  if (!why.empty() && !state->last_epoch_taken_back) {
    log(RollBack(net, adam, dir, c, why, state));
    state->last_epoch_taken_back = true;
  }
  return rows;
}

// Distributed, every rank must resume from the same epoch: the model folder has to be one folder
// that every rank sees (a shared file system across machines).
void CheckResumeAgrees(const StageContext& c, const fs::path& state_file, int epoch) {
  if (!c.group) return;
  torch::Tensor e =
      torch::tensor({static_cast<double>(epoch)}, torch::TensorOptions().dtype(torch::kDouble));
  std::vector<torch::Tensor> v{e};
  c.group->Broadcast(v, "the resume check");
  const int rank0_epoch = static_cast<int>(e.item<double>());
  if (rank0_epoch != epoch) {
    throw Error(state_file.string() + ": " + c.group->world().RankName() +
                " would resume after epoch " + std::to_string(epoch) + ", rank 0 after epoch " +
                std::to_string(rank0_epoch) +
                "; every rank must see the same model folder (a shared file system)");
  }
}

// Whether the wall-clock budget ends the stage before the next epoch: rank 0's clock decides for
// every rank.
bool BudgetEnds(const StageContext& c, double elapsed_s, double last_epoch_s) {
  double stop = c.o.stage_budget_minutes > 0 && last_epoch_s > 0 &&
                elapsed_s + last_epoch_s > 60 * c.o.stage_budget_minutes;
  if (c.group) {
    torch::Tensor t = torch::tensor({stop}, torch::TensorOptions().dtype(torch::kDouble));
    std::vector<torch::Tensor> v{t};
    c.group->Broadcast(v, "the budget decision");
    stop = t.item<double>();
  }
  return stop != 0;
}

// What one stage trains and validates on. The samples may be redrawn each epoch (`redraw`).
struct StageData {
  const std::vector<Frame>& train_frames;
  const std::vector<Item>& train_items;
  const ItemSource& redraw;
  const std::vector<Frame>& val_frames;
  const std::vector<Item>& val_items;
};

// One stage of the cascade, epoch by epoch: start (fresh, from other weights, or resumed), then
// per epoch train, validate, apply the schedule and the divergence guard, and write the
// checkpoints and the log; finally the stage's best weights become MODEL/NAME.pt.
class StageTrainer {
 public:
  // `index`: the stage's place in the cascade (0: coarse), which seeds its initialisation.
  StageTrainer(std::string name, int index, const fs::path& model, const StageContext& context,
               const StageData& data, const std::function<void(const std::string&)>& log)
      : name_(std::move(name)),
        index_(index),
        model_(model),
        dir_(model / name_),
        context_(context),
        o_(context.o),
        data_(data),
        log_(log),
        net_(o_.Network()),
        train_rgb_{&data.train_frames, {}, o_.compute.fast_paths},
        val_rgb_{&data.val_frames, {}, o_.compute.fast_paths} {}

  StageSummary Run(const std::string& init_weights, bool resume) {
    Start(init_weights, resume);
    summary_.stop_reason = StopReason::kEpochs;
    for (int epoch = state_.epoch + 1; epoch <= o_.epochs; ++epoch) {
      if (StopsBefore(epoch)) break;
      RunEpoch(epoch);
    }
    return Finish();
  }

 private:
  void Start(const std::string& init_weights, bool resume) {
    if (context_.writer()) fs::create_directories(dir_);
    net_->Initialise(DeriveSeed(o_.seed, Stream::kInitialisation, index_));
    if (!init_weights.empty()) LoadWeights(net_, init_weights);
    net_->to(context_.device);
    net_->SetCompute(o_.compute);
    adam_ = std::make_unique<torch::optim::Adam>(net_->parameters(),
                                                 torch::optim::AdamOptions(o_.learning_rate));
    state_.lr = o_.learning_rate;
    const fs::path state_file = dir_ / "state.yaml";
    if (resume && fs::exists(state_file)) {
      log_rows_ = ResumeStage(net_, *adam_, dir_, context_, &state_,
                              [&](const std::string& l) { log_(name_ + ": " + l); });
    }
    CheckResumeAgrees(context_, state_file, state_.epoch);
    SyncFromRankZero(net_, context_, true);
    SetLearningRate(*adam_, state_.lr);
    if (!init_weights.empty() && state_.epoch == 0 && o_.divergence_factor > 0) {
      // The divergence guard's reference for the first epochs: what the start already does.
      state_.start_val_loss = Evaluate(net_, val_rgb_, data_.val_items, context_).loss;
      if (context_.writer()) SaveAtomically(net_, dir_ / "start.pt");
      log_(name_ + ": starting weights (" + init_weights + ") at validation loss " +
           FormatNumber(state_.start_val_loss));
    }
    summary_.stage = name_;
    summary_.train_samples = static_cast<std::int64_t>(data_.train_items.size());
    summary_.val_samples = static_cast<std::int64_t>(data_.val_items.size());
    stage_start_ = Clock::now();
    if (o_.freeze_rgb_after_epochs > 0)
      CheckFeaturesFit(data_.train_frames.size() + data_.val_frames.size(), net_);
  }

  double Elapsed() const {
    return std::chrono::duration<double>(Clock::now() - stage_start_).count();
  }

  // Early stopping, or the wall-clock budget, ends the stage before `epoch`.
  bool StopsBefore(int epoch) {
    if (state_.bad_for_stop >= o_.early_stop_epochs) {
      summary_.stop_reason = StopReason::kEarlyStop;
      return true;
    }
    if (BudgetEnds(context_, Elapsed(), last_epoch_s_)) {
      summary_.stop_reason = StopReason::kBudget;
      log_(name_ + ": stopping before epoch " + std::to_string(epoch) +
           ", which would end past the " + FormatNumber(o_.stage_budget_minutes) + " min budget");
      return true;
    }
    return false;
  }

  // Progress lines inside an epoch. Made when the batches start: the redraw and a feature cache
  // before them (13 min on the perspectives set) would make the rate and the end wrong.
  BatchProgress EpochProgress(int epoch) {
    return [this, epoch, clock = ProgressClock(o_.progress_interval_s)](
               std::size_t done, std::size_t total, double loss) mutable {
      double per_s = 0, left_s = 0;
      if (!clock.Due(done, total, &per_s, &left_s)) return;
      char line[192];
      std::snprintf(line, sizeof(line),
                    "%s epoch %d/%d: %zu of %zu samples (%.0f %%), train loss so far %.4f, %.0f "
                    "samples/s, training ends in ~%.0f s",
                    name_.c_str(), epoch, o_.epochs, done, total, 100.0 * done / total, loss, per_s,
                    left_s);
      log_(line);
    };
  }

  void RunEpoch(int epoch) {
    const auto t0 = Clock::now();
    // Each epoch's dropout masks from its own seed: a resumed run trains as an uninterrupted one.
    torch::manual_seed(
        Rng::DeriveSeed(DeriveSeed(o_.seed, Stream::kNetworkDropout, index_), epoch));
    std::vector<Item> redrawn;
    if (data_.redraw && epoch > 1) redrawn = data_.redraw(epoch);
    const std::vector<Item>& epoch_items = redrawn.empty() ? data_.train_items : redrawn;
    const bool frozen = o_.freeze_rgb_after_epochs > 0 && epoch > o_.freeze_rgb_after_epochs;
    if (frozen && !train_rgb_.features.defined())
      log_(name_ + ": " +
           FreezeRgbStream(net_, context_, &train_rgb_, &val_rgb_, name_, dir_ / kFeatureFile,
                           log_));
    const double train_loss =
        TrainEpoch(net_, *adam_, context_, train_rgb_, epoch_items,
                   ShuffledOrder(epoch_items.size(), o_.seed, epoch), EpochProgress(epoch));
    const double train_s = std::chrono::duration<double>(Clock::now() - t0).count();
    trained_samples_ += static_cast<double>(epoch_items.size());
    training_seconds_ += train_s;
    CheckReplicasAgree(net_, context_, epoch);
    SyncFromRankZero(net_, context_, false);
    const Metrics v = Evaluate(net_, val_rgb_, data_.val_items, context_);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    last_epoch_s_ = seconds;
    state_.epoch = epoch;
    std::string rolled_back;
    const std::string why = Divergence(o_, state_, v.loss, train_loss);
    state_.lowest_train_loss = std::min(state_.lowest_train_loss, train_loss);
    state_.last_epoch_taken_back = !why.empty();
    if (!why.empty()) {
      ++state_.bad_for_stop;
      rolled_back = RollBack(net_, *adam_, dir_, context_, why, &state_);
      // Back to weights from before the freeze, the stream is another: features from this one
      // would train the head on inputs the saved model never computes.
      if (train_rgb_.features.defined() && StreamKey(net_) != train_rgb_.stream_key) {
        train_rgb_.features = val_rgb_.features = torch::Tensor();
        rolled_back += "; its RGB stream is that epoch's, so its features are cached again";
      }
    } else if (UpdateSchedule(o_, v.loss, epoch, &state_, *adam_)) {
      if (context_.writer()) {
        SaveAtomically(net_, dir_ / "best.pt");
        SaveAtomically(*adam_, dir_ / "best_optimizer.pt");
      }
      summary_.best_val_total_deg = v.total;
    }
    const EpochResult r{epoch, train_loss, v, state_.lr, seconds, train_s, epoch_items.size()};
    log_rows_.push_back(r.LogRow());
    if (context_.writer()) WriteEpoch();
    double eta = seconds * (o_.epochs - epoch);
    if (o_.stage_budget_minutes > 0)
      eta = std::min(eta, std::max(0.0, 60 * o_.stage_budget_minutes - Elapsed()));
    log_(r.LogLine(name_, o_.epochs, eta));
    if (!rolled_back.empty()) log_(name_ + ": " + rolled_back);
  }

  // The log, the last weights and optimiser state, and the schedule's state: what a resumed run
  // starts from.
  void WriteEpoch() {
    std::string text =
        "epoch,train_loss,val_loss,val_tilt_deg,val_pan_deg,val_roll_deg,val_total_deg,lr,"
        "seconds\n";
    for (const auto& row : log_rows_) text += row + "\n";
    WriteFileAtomically((dir_ / "log.csv").string(), text);
    SaveAtomically(net_, dir_ / "last.pt");
    SaveAtomically(*adam_, dir_ / "optimizer.pt");
    WriteFileAtomically((dir_ / "state.yaml").string(), ToYaml(state_));
  }

  StageSummary Finish() {
    // Every epoch taken back to the weights it started from: the stage keeps those.
    const bool kept_start =
        state_.best_epoch == 0 && state_.epoch > 0 && fs::exists(dir_ / "start.pt");
    if (state_.best_epoch == 0 && !kept_start)
      throw Error(name_ + ": no epoch was trained (epochs = " + std::to_string(o_.epochs) + ")");
    if (kept_start) log_(name_ + ": no epoch improved on its starting weights; keeping them");
    if (context_.writer()) {
      fs::copy_file(dir_ / (kept_start ? "start.pt" : "best.pt"), model_ / (name_ + ".pt"),
                    fs::copy_options::overwrite_existing);
    }
    // The next stage (on every rank) reads what rank 0 has just written.
    if (context_.group) context_.group->Barrier("the end of the " + name_ + " stage");
    summary_.epochs_run = state_.epoch;
    summary_.best_epoch = state_.best_epoch;
    // A resumed stage whose best epoch came before this run: its error is in the log.
    const auto best_row = static_cast<std::size_t>(state_.best_epoch - 1);
    if (summary_.best_val_total_deg == 0 && best_row < log_rows_.size()) {
      std::vector<std::string> fields;
      std::stringstream row(log_rows_[best_row]);
      for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
      if (fields.size() > 6) summary_.best_val_total_deg = std::stod(fields[6]);  // val_total_deg
    }
    summary_.best_val_loss = state_.best_val_loss;
    summary_.seconds = Elapsed();
    summary_.samples_per_second = training_seconds_ > 0 ? trained_samples_ / training_seconds_ : 0;
    return summary_;
  }

  const std::string name_;
  const int index_;
  const fs::path model_, dir_;
  const StageContext& context_;
  const TrainOptions& o_;
  const StageData& data_;
  const std::function<void(const std::string&)>& log_;
  CalibNet net_;
  std::unique_ptr<torch::optim::Adam> adam_;  // made after the weights are loaded
  EpochState state_;
  std::vector<std::string> log_rows_;
  StageSummary summary_;
  RgbSource train_rgb_, val_rgb_;
  Clock::time_point stage_start_;
  double trained_samples_ = 0, training_seconds_ = 0, last_epoch_s_ = 0;
};

// D' from D: each sample corrected by a trained stage (the coarse net, or a fine one for the next
// fine stage), re-projected and relabelled with the residual.
std::vector<Item> Residuals(CalibNet& stage, const RgbSource& rgb, const std::vector<Item>& items,
                            const Normalisation& n, const SampleOptions& so,
                            const torch::Device& device) {
  const std::vector<Frame>& frames = *rgb.frames;
  const auto pred = Predict(stage, rgb, items, n, 64, device);
  std::vector<Item> out(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Frame& f = frames[items[i].frame];
    const Eigen::Quaterniond q_hat =
        pred[i].coeffs().norm() > 1e-12 ? pred[i].normalized() : Eigen::Quaterniond::Identity();
    out[i].frame = items[i].frame;
    out[i].kept = items[i].kept;
    out[i].H = ApplyCorrection(q_hat, items[i].H);
    std::vector<Eigen::Vector3d> subset;
    out[i].radar =
        SparseRadar::From(RadarImage(f.camera.Rescaled(so.width_px, so.height_px), out[i].H,
                                     PointsOf(f, items[i], &subset), &out[i].projected));
    out[i].label = ResidualLabel(items[i].label, q_hat);
  }
  return out;
}

// A trained stage, fixed while the stages after it train on its residuals. Its RGB features per
// training frame serve every epoch's residuals (the same predictions as from the images, a full
// forward pass cheaper).
struct FixedStage {
  CalibNet net;
  RgbSource train, val;
};

FixedStage LoadFixedStage(const fs::path& weights, const StageContext& c,
                          const std::vector<Frame>& train_frames,
                          const std::vector<Frame>& val_frames,
                          const std::function<void(const std::string&)>& log) {
  const TrainOptions& o = c.o;
  const Normalisation& norm = c.norm;
  const torch::Device& device = c.device;
  CalibNet net(o.Network());
  LoadCheckpoint(net, weights.string());
  net->to(device);
  net->eval();
  net->SetCompute(o.compute);
  net->FoldBatchNorm();
  FixedStage f{net,
               {&train_frames, {}, net->compute().fast_paths},
               {&val_frames, {}, net->compute().fast_paths}};
  if (o.redraw_each_epoch && FeaturesFit(train_frames.size(), net)) {
    const std::string stage = weights.stem().string() + " (fixed)";
    f.train.stream_key = StreamKey(net);
    const std::string how = CachedFeatures(
        weights.parent_path() / weights.stem() / kFixedFeatureFile,
        FeaturesKey(f.train.stream_key, {&train_frames}, norm), c.writer(), {&f.train.features},
        [&] {
          return std::vector<torch::Tensor>{
              RgbFeaturesOf(net, train_frames, norm, device,
                            FramesProgress(stage + ": caching its RGB stream's features",
                                           train_frames.size(), o.progress_interval_s, log))};
        },
        stage, log);
    log(stage + ": its features of " + std::to_string(train_frames.size()) + " training frames (" +
        how + ")");
  }
  return f;
}

// "200" or "33-34": how many validation samples each rank predicts.
std::string ValidationShare(std::size_t n, int ranks) {
  const std::size_t lo = n / ranks, hi = (n + ranks - 1) / ranks;
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

}  // namespace

std::string StageName(int index) {
  return index == 0 ? "coarse" : index == 1 ? "fine" : "fine" + std::to_string(index);
}

bool TrainOptions::IsValid(std::string* why) const {
  const Validator v("train.");
  Validate(v);
  return v.Report(why);
}

void TrainOptions::Validate(const Validator& v) const {
  if (epochs < 1) return v.Fail("epochs", " must be >= 1, got " + std::to_string(epochs));
  if (batch_size < 1)
    return v.Fail("batch_size", " must be >= 1, got " + std::to_string(batch_size));
  if (!(learning_rate > 0) || !std::isfinite(learning_rate))
    return v.Fail("learning_rate", " must be > 0, got " + FormatNumber(learning_rate));
  if (!(lr_factor > 0 && lr_factor <= 1))
    return v.Fail("lr_factor", " must be in (0, 1], got " + FormatNumber(lr_factor));
  if (lr_patience_epochs < 1)
    return v.Fail("lr_patience_epochs", " must be >= 1, got " + std::to_string(lr_patience_epochs));
  if (early_stop_epochs < 1)
    return v.Fail("early_stop_epochs", " must be >= 1, got " + std::to_string(early_stop_epochs));
  if (!(divergence_factor == 0 || divergence_factor > 1) || !std::isfinite(divergence_factor))
    return v.Fail("divergence_factor",
                  " must be 0 (off) or > 1, got " + FormatNumber(divergence_factor));
  if (!(training_divergence_factor == 0 || training_divergence_factor > 1) ||
      !std::isfinite(training_divergence_factor))
    return v.Fail("training_divergence_factor",
                  " must be 0 (off) or > 1, got " + FormatNumber(training_divergence_factor));
  if (!(geodesic_alpha >= 0))
    return v.Fail("geodesic_alpha", " must be >= 0, got " + FormatNumber(geodesic_alpha));
  if (loss_axis_weights.size() != 3)
    return v.Fail("loss_axis_weights", " must be [tilt, pan, roll], got " +
                                           std::to_string(loss_axis_weights.size()) + " values");
  for (double w : loss_axis_weights) {
    if (!(w > 0) || !std::isfinite(w))
      return v.Fail("loss_axis_weights", " must be > 0, got " + FormatNumber(w));
  }
  if (loss == LossFunction::kGeodesic &&
      (loss_axis_weights[0] != 1 || loss_axis_weights[1] != 1 || loss_axis_weights[2] != 1))
    return v.Fail("loss_axis_weights", " apply to the euclidean loss only");
  if (!(dropout >= 0 && dropout < 1))
    return v.Fail("dropout", " must be in [0, 1), got " + FormatNumber(dropout));
  if (fine_stages < 1 || fine_stages > 3)
    return v.Fail("fine_stages", " must be in [1, 3], got " + std::to_string(fine_stages));
  if (!(stage_budget_minutes >= 0) || !std::isfinite(stage_budget_minutes))
    return v.Fail("stage_budget_minutes",
                  " must be >= 0 (0: no budget), got " + FormatNumber(stage_budget_minutes));
  if (!(progress_interval_s >= 0) || !std::isfinite(progress_interval_s))
    return v.Fail("progress_interval_s",
                  " must be >= 0 (0: no progress lines), got " + FormatNumber(progress_interval_s));
  if (freeze_rgb_after_epochs < 0)
    return v.Fail("freeze_rgb_after_epochs",
                  " must be >= 0 (0: never), got " + std::to_string(freeze_rgb_after_epochs));
  if (camera_turn_deg.size() != 3)
    return v.Fail("camera_turn_deg", " must be [tilt, pan, roll], got " +
                                         std::to_string(camera_turn_deg.size()) + " values");
  for (double a : camera_turn_deg) {
    if (!(a >= 0 && a <= 20))
      return v.Fail("camera_turn_deg", " must be in [0, 20] degrees, got " + FormatNumber(a));
  }
  if (!(detection_dropout >= 0 && detection_dropout < 1))
    return v.Fail("detection_dropout", " must be in [0, 1) (the largest share dropped), got " +
                                           FormatNumber(detection_dropout));
  if (samples_per_frame < 1)
    return v.Fail("samples_per_frame", " must be >= 1, got " + std::to_string(samples_per_frame));
  if (threads < 0) return v.Fail("threads", " must be >= 0, got " + std::to_string(threads));
  if (loader_threads < 0 || loader_threads > 64)
    return v.Fail("loader_threads", " must be in [0, 64], got " + std::to_string(loader_threads));
  compute.Validate(v.Scope("compute"));
  sample.Validate(v.Scope("sample"));
}

TrainOptions LoadTrainOptions(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigDocument doc = path.empty() ? ConfigDocument::FromString("{}", "the training defaults")
                                    : ConfigDocument::FromFile(path);
  for (const std::string& assignment : overrides) doc.Override(assignment);
  TrainOptions o;
  doc.Read(&o);
  const Validator v;  // file keys: "sample.width_px", not "train.sample.width_px"
  o.Validate(v);
  if (!v.ok()) doc.ThrowInvalid(v);
  return o;
}

namespace {

// The model's input normalisation: its own when resuming or training the fine stage alone,
// else the --init-from model's, else computed from the training samples.
Normalisation StartingNormalisation(const TrainRequest& req, const fs::path& norm_file,
                                    const std::vector<Frame>& train_frames,
                                    const std::vector<Item>& train_items,
                                    const std::function<void(const std::string&)>& log) {
  const TrainOptions& o = req.options;
  Normalisation norm;
  if ((req.resume || req.stage == Stage::kFine) && fs::exists(norm_file)) {
    ConfigDocument::FromFile(norm_file.string()).Read(&norm);
  } else if (!req.init_from.empty() && fs::exists(fs::path(req.init_from) / "normalisation.yaml")) {
    ConfigDocument::FromFile((fs::path(req.init_from) / "normalisation.yaml").string()).Read(&norm);
    // The option decides how this run's radar input is scaled, not the model it starts from:
    // otherwise a summed model fine-tuned with radar_per_detection=true would silently go on
    // summing (and the reverse).
    const bool averaged = norm.radar_reference_detections > 0;
    if (averaged != o.radar_per_detection) {
      norm.radar_reference_detections = o.radar_per_detection ? MeanProjected(train_items) : 0;
      char reference[32];
      std::snprintf(reference, sizeof(reference), "%.1f", norm.radar_reference_detections);
      log("--init-from " + req.init_from + ": that model " + (averaged ? "averages" : "sums") +
          " its radar input over the detections, this run " +
          (o.radar_per_detection
               ? std::string("averages it (radar_per_detection=true, reference ") + reference +
                     " detections)"
               : std::string("sums it (radar_per_detection=false)")) +
          ": its radar weights start on another input scale");
    }
  } else {
    norm = ComputeNormalisation(train_frames, train_items, o.radar_per_detection);
  }
  return norm;
}

}  // namespace

std::vector<StageSummary> Train(const TrainRequest& request,
                                const std::function<void(const std::string&)>& rank_log) {
  // --init-from takes a shipped model's name too.
  TrainRequest resolved = request;
  if (!resolved.init_from.empty()) {
    try {
      resolved.init_from = ResolveModel(request.init_from);
    } catch (const Error& e) {
      throw Error("--init-from: " + std::string(e.what()));
    }
  }
  const TrainRequest& req = resolved;
  const TrainOptions& o = req.options;
  // Distributed, rank 0 alone logs and writes; the others fail loudly or stay quiet.
  const bool writer = req.world.rank == 0;
  const std::function<void(const std::string&)> log = writer ? rank_log : [](const std::string&) {};
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  if (req.train_data.empty()) throw Error("no training data given (--data)");
  if (req.val_data.empty()) throw Error("no validation data given (--val)");
  if (o.device == Device::kCuda && !torch::cuda::is_available()) {
    throw Error(
        "--device cuda: CUDA is not available to this build (Debian's libtorch is CPU-only; build "
        "radcam "
        "against a CUDA libtorch through CMAKE_PREFIX_PATH and run on a machine with a GPU)");
  }
  const torch::Device device(o.device == Device::kCuda ? torch::kCUDA : torch::kCPU);
  KeepFreedMemoryForReuse();
  // A rank takes the cores its launcher gave it, else its share of the machine's idle ones.
  torch::set_num_threads(o.threads > 0 ? o.threads
                         : req.world.cpus_per_rank > 0
                             ? req.world.cpus_per_rank
                             : std::max(1, IdleCores() / req.world.local_size));
  const fs::path model(req.out);
  if (writer) fs::create_directories(model);
  std::unique_ptr<ProcessGroup> group;
  if (req.world.distributed()) group = ProcessGroup::Connect(req.world);

  log("compute: " + o.compute.Describe() + ", " + std::to_string(torch::get_num_threads()) +
      " torch threads");
  const auto train_frames =
      LoadFrames(req.train_data, o.sample, o.loader_threads + 1, log,
                 CameraTurns{o.camera_turn_deg, DeriveSeed(o.seed, Stream::kCameraTurns, 0)});
  const auto val_frames = LoadFrames(req.val_data, o.sample, o.loader_threads + 1, log);
  const auto train_items = BuildItems(train_frames, o, DeriveSeed(o.seed, Stream::kTrainSamples, 0),
                                      req.train_data.front(), o.detection_dropout);
  const auto val_items =
      BuildItems(val_frames, o, DeriveSeed(o.seed, Stream::kValSamples, 0), req.val_data.front());
  char mean_detections[32];
  std::snprintf(mean_detections, sizeof(mean_detections), "%.1f", MeanProjected(train_items));
  log("samples: " + std::to_string(train_items.size()) + " for training (" + mean_detections +
      " detections in the image on average" +
      (o.detection_dropout > 0 ? ", after detection_dropout" : "") + "), " +
      std::to_string(val_items.size()) + " for validation (frames with fewer than " +
      std::to_string(o.sample.min_projected) + " projected detections after " +
      std::to_string(o.sample.max_draws) + " draws are dropped)");
  if (group) {
    const std::size_t share = train_items.size() / group->size();
    log("distributed: " + std::to_string(group->size()) + " ranks (" + req.world.launcher +
        ", c10d over Gloo, rendezvous at " + req.world.master_addr + ":" +
        std::to_string(req.world.master_port) + "); each rank trains on " + std::to_string(share) +
        " of every epoch's " + std::to_string(train_items.size()) + " samples in batches of " +
        std::to_string(o.batch_size) + " (" + std::to_string(o.batch_size * group->size()) +
        " per optimiser step) and validates " + ValidationShare(val_items.size(), group->size()) +
        " of the " + std::to_string(val_items.size()) + " validation samples");
  }

  const fs::path norm_file = model / "normalisation.yaml";
  Normalisation norm = StartingNormalisation(req, norm_file, train_frames, train_items, log);
  if (writer) {
    WriteFileAtomically(norm_file.string(), ToYaml(norm));
    TrainOptions written = o;
    WriteFileAtomically((model / "train.yaml").string(),
                        "# the training config of this model\n" + ToYaml(written));
  }
  const StageContext context{o, norm, device, group.get()};

  std::vector<StageSummary> summaries;
  auto init = [&](const char* stage) {
    if (req.init_from.empty()) return std::string();
    const std::string p = StageWeightsFile(req.init_from, stage);
    if (p.empty())
      throw Error("--init-from " + req.init_from + ": no " + stage + ".pt in that model folder");
    return p;
  };
  // Redrawn samples: epoch e of each stage draws from its own seed, so a resumed run sees the
  // same samples as an uninterrupted one.
  auto draw = [&](std::uint64_t stage, int epoch) {
    return BuildItems(train_frames, o,
                      Rng::DeriveSeed(DeriveSeed(o.seed, Stream::kRedraw, stage), epoch),
                      req.train_data.front(), o.detection_dropout);
  };
  if (req.stage != Stage::kFine) {
    ItemSource redraw;
    if (o.redraw_each_epoch) redraw = [&](int epoch) { return draw(0, epoch); };
    const StageData data{train_frames, train_items, redraw, val_frames, val_items};
    summaries.push_back(
        StageTrainer("coarse", 0, model, context, data, log).Run(init("coarse"), req.resume));
    if (writer) PlotCurves(model, o.fine_stages);
  }
  if (req.stage != Stage::kCoarse) {
    // The stages already trained, fixed from here on: each fine stage trains on the residuals
    // they leave, recomputed through all of them when the samples are redrawn.
    std::vector<FixedStage> fixed;
    auto fix = [&](const std::string& name) {
      const fs::path weights = model / (name + ".pt");
      if (!fs::exists(weights))
        throw Error(req.out + ": stage " + StageName(static_cast<int>(fixed.size()) + 1) +
                    " needs a trained " + name + ".pt there");
      fixed.push_back(LoadFixedStage(weights, context, train_frames, val_frames, log));
    };
    auto residuals = [&](std::vector<Item> items, bool val) {
      for (FixedStage& f : fixed)
        items = Residuals(f.net, val ? f.val : f.train, items, norm, o.sample, device);
      return items;
    };
    fix("coarse");
    for (int k = 1; k <= o.fine_stages; ++k) {
      const std::string name = StageName(k);
      const auto train_k = residuals(train_items, false);
      const auto val_k = residuals(val_items, true);
      ItemSource redraw;
      if (o.redraw_each_epoch)
        redraw = [&, k](int epoch) { return residuals(draw(k, epoch), false); };
      // --init-from a model with fewer fine stages starts the new ones as below.
      std::string start;
      if (!req.init_from.empty() && (k == 1 || !StageWeightsFile(req.init_from, name).empty()))
        start = init(name.c_str());
      if (start.empty() && o.fine_starts_from_coarse)
        start = (model / (StageName(k - 1) + ".pt")).string();
      const StageData data{train_frames, train_k, redraw, val_frames, val_k};
      summaries.push_back(StageTrainer(name, k, model, context, data, log).Run(start, req.resume));
      if (writer) PlotCurves(model, o.fine_stages);
      if (k < o.fine_stages) fix(name);
    }
  }
  if (writer) RemoveFeatureFiles(model, log);
  return summaries;
}

}  // namespace radcam::train
