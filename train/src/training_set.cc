#include "training_set.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/flat_radar.h"
#include "radcam/core/random.h"
#include "radcam/core/rigid.h"
#include "radcam/core/rotation.h"

namespace radcam::train {
namespace {

// Each detection of `points` kept with probability 1 - q, q ~ U(0, dropout): their indices.
std::vector<int> DropDetections(std::size_t points, double dropout, Rng& rng) {
  const double q = rng.Uniform(0, dropout);
  std::vector<int> kept;
  for (std::size_t i = 0; i < points; ++i) {
    if (rng.Uniform01() >= q) kept.push_back(static_cast<int>(i));
  }
  return kept;
}

}  // namespace

const std::vector<Eigen::Vector3d>& PointsOf(const Frame& f, const Item& it,
                                             std::vector<Eigen::Vector3d>* storage) {
  if (it.kept.empty()) return f.points;
  storage->clear();
  for (int i : it.kept) storage->push_back(f.points[i]);
  return *storage;
}

std::vector<Frame> LoadFrames(const std::vector<std::string>& folders, const SampleOptions& so,
                              int threads, const std::function<void(const std::string&)>& log,
                              const CameraTurns& turns) {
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

std::vector<Item> BuildItems(const std::vector<Frame>& frames, const TrainOptions& o,
                             std::uint64_t seed, const std::string& what, double dropout) {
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

double MeanProjected(const std::vector<Item>& items) {
  double detections = 0;
  for (const Item& it : items) detections += it.projected;
  return detections / std::max<std::size_t>(1, items.size());
}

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

double FlatRadarShare(const std::vector<Frame>& frames) {
  if (frames.empty()) return 0;
  const auto flat =
      std::count_if(frames.begin(), frames.end(), [](const Frame& f) { return AllFlat(f.points); });
  return static_cast<double>(flat) / static_cast<double>(frames.size());
}

std::vector<int> ShuffledOrder(std::size_t n, std::uint64_t seed, int epoch) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng shuffle(DeriveSeed(seed, Stream::kShuffle, epoch));
  for (std::size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[shuffle.NextU64() % i]);
  return order;
}

}  // namespace radcam::train
