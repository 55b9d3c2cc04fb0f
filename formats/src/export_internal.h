#pragma once

// What the exporters share (formats/src/export*.cc).

#include <filesystem>
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/formats/export.h"

namespace radcam {

// The pinhole image of a distorted camera with the same K: each output pixel samples the raw
// image where the distortion model puts its ray (bilinear).
cv::Mat UndistortToSameK(const cv::Mat& raw, const CameraModel& camera);

// Runs `write` into OUT.partial and renames it to OUT when it returns: the export is whole or
// absent. An existing OUT is refused untouched; on failure the partial folder is removed and the
// error passed on.
ExportSummary ExportWhole(
    const std::string& out,
    const std::function<ExportSummary(const std::filesystem::path& tmp)>& write);

}  // namespace radcam
