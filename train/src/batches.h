#pragma once

// Batches for the network: the samples' radar images and labels, with the frames' images or the
// frozen RGB stream's cached features, assembled on a loader thread while the network trains.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include <torch/torch.h>

#include "radcam/train/model.h"
#include "radcam/train/network.h"
#include "training_set.h"

namespace radcam::train {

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
                std::size_t begin, std::size_t end, const Normalisation& n);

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

std::vector<Eigen::Quaterniond> Predict(CalibNet& net, const RgbSource& rgb,
                                        const std::vector<Item>& items, const Normalisation& n,
                                        int batch, const torch::Device& device);

}  // namespace radcam::train
