#pragma once

// The picture of a training run: every stage's training and validation loss against epoch.

#include <filesystem>

namespace radcam::train {

// The learning curves of the stages as a PNG: train and validation loss against epoch.
void PlotCurves(const std::filesystem::path& model, int fine_stages);

}  // namespace radcam::train
