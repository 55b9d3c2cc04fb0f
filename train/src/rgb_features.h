#pragma once

// The RGB stream's features, computed once per frame where the stream is frozen or fixed, and
// kept on disk for a resumed run (feature_cache.h): what they cost in memory, what they depend
// on, and freezing a stage's stream.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "batches.h"
#include "progress.h"
#include "radcam/train/network.h"
#include "stage.h"
#include "training_set.h"

namespace radcam::train {

// The RGB stream's output for every frame, computed once (the stream in evaluation mode). Not
// under InferenceMode: the features feed layers that train and save their inputs for backward.
// `progress` gets the frames done after each batch.
torch::Tensor RgbFeaturesOf(CalibNet& net, const std::vector<Frame>& frames, const Normalisation& n,
                            const torch::Device& device, const FramesDone& progress);

// Whether caching the RGB features of `frames` frames stays within a quarter of the machine's
// memory.
bool FeaturesFit(std::size_t frames, const CalibNet& net);

void CheckFeaturesFit(std::size_t frames, const CalibNet& net);

// The feature caches in a stage's folder: its own frozen stream's, and its stream's as a fixed
// stage of later ones (folded batch norm, so other numbers). Kept while a run may resume.
constexpr const char* kFeatureFile = "rgb_features.bin";
constexpr const char* kFixedFeatureFile = "rgb_features_fixed.bin";

// A finished run resumes only when given more epochs or stages, and would not want gigabytes of
// features kept for that in every model folder it leaves.
void RemoveFeatureFiles(const std::filesystem::path& model,
                        const std::function<void(const std::string&)>& log);

// The weights (and running statistics) of the RGB stream and the paths it runs on: what its
// output depends on besides the frames.
std::uint64_t StreamKey(CalibNet& net);

// What the cached features of `sets` (their images as the network sees them, standardised by
// `n`) depend on: ~3 s for the 39,700 frames of the perspectives set, against 13 min to compute.
std::uint64_t FeaturesKey(std::uint64_t stream_key,
                          const std::vector<const std::vector<Frame>*>& sets,
                          const Normalisation& n);

// The features of `sets` read from `file` where it holds them (`key`), else computed by
// `compute` and, by the writing rank, kept there for a resumed run (a failure to keep them is
// logged, not fatal). Returns their size, the time taken and how they came, for the log line.
std::string CachedFeatures(const std::filesystem::path& file, std::uint64_t key, bool writer,
                           std::vector<torch::Tensor*> out,
                           const std::function<std::vector<torch::Tensor>()>& compute,
                           const std::string& stage,
                           const std::function<void(const std::string&)>& log);

// Freezes the RGB stream: no gradients (an undefined grad makes Adam skip the parameter; a zero
// one would still move it by its momentum), running statistics fixed, features computed once.
// Returns the log line. The caching is a forward pass over every frame (minutes where an epoch
// takes half an hour), so it logs progress lines as the epochs do.
std::string FreezeRgbStream(CalibNet& net, const StageContext& c, RgbSource* train, RgbSource* val,
                            const std::string& stage, const std::filesystem::path& cache,
                            const std::function<void(const std::string&)>& log);

}  // namespace radcam::train
