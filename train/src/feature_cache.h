#pragma once

// Cached RGB features on disk. A frozen or fixed RGB stream's features of every training frame
// take minutes to compute (13 min for the 39,700 frames of the perspectives set on 2 cores), and
// a run killed at a session's end computed them again when resumed. The trainer keeps them
// beside the stage's checkpoints until it returns, under a key of everything they depend on, so
// a resumed run reads them back (the same bytes an uninterrupted run used) or, where anything
// changed, computes them again.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <torch/torch.h>

namespace radcam::train {

// A 64-bit hash that runs over gigabytes in seconds (8 bytes a step); not cryptographic.
class FeatureKey {
 public:
  FeatureKey& Add(const void* bytes, std::size_t n);
  FeatureKey& Add(std::uint64_t value) { return Add(&value, sizeof value); }
  FeatureKey& Add(double value) { return Add(&value, sizeof value); }
  // The values of a module's parameters and buffers, in order, with their shapes.
  FeatureKey& Add(const torch::nn::Module& module);
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0x9e3779b97f4a7c15ULL;
};

// Writes `tensors` (CPU) with `key` through a temporary file and a rename. Throws radcam::Error
// naming the file (disk full, ...), leaving no file behind.
void WriteFeatureFile(const std::filesystem::path& file, std::uint64_t key,
                      const std::vector<torch::Tensor>& tensors);

// The tensors of `file` if it holds `key`; empty, with `why` saying so, when the file is missing
// (why empty), holds another key, or is not whole.
std::vector<torch::Tensor> ReadFeatureFile(const std::filesystem::path& file, std::uint64_t key,
                                           std::string* why);

}  // namespace radcam::train
