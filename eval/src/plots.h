#pragma once

// The pictures of an evaluation report (report.cc writes them beside report.md).

#include <filesystem>

#include <opencv2/core.hpp>

#include "radcam/eval/evaluate.h"

namespace radcam::eval {

void WritePng(const cv::Mat& img, const std::filesystem::path& path);

// Signed error per axis of every sample, initial against fine, like the paper's Fig. 3.
void Histograms(const Report& rep, const std::filesystem::path& path);

// Static protocol: the distribution of the per-decalibration mean errors.
void StaticDistribution(const Report& rep, const std::filesystem::path& path);

// Temporal protocol: mean error against window length.
void TemporalCurve(const Report& rep, const std::filesystem::path& path);

}  // namespace radcam::eval
