#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace radcam {

// The PNG file of an 8-bit grey (CV_8UC1), BGR (CV_8UC3) or BGRA (CV_8UC4) image, as any PNG
// reader decodes it back to the same pixels. Why not OpenCV's: a generated frame with sensor noise
// has few repeated strings, so zlib's string search and even its Huffman-only path spend their time
// for almost nothing; this encoder keeps libpng's filter choice (the smallest sum of absolute
// residuals per row) and codes the residuals with one Huffman table per block of rows, a few times
// faster at about the same size (docs/experiments/speed.md, "A PNG encoder of radcam's own").
// Throws radcam::Error for an empty image or another type; `where` names it in the message.
std::string EncodePng(const cv::Mat& image, const std::string& where);

// Whether EncodePng takes `image`: non-empty, 8-bit, 1, 3 or 4 channels.
bool CanEncodePng(const cv::Mat& image);

}  // namespace radcam
