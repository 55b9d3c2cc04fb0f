#pragma once

// The ground-per-pixel composite (RenderOptions::ground_per_pixel): a supersampled colour pass
// whose ground samples are placeholders, and a ground image shaded once per output pixel,
// filtered down into the output image.

#include <opencv2/core.hpp>

namespace radcam::render {

// samples: CV_8UC4 RGBA of (ss * W) x (ss * H). A sample of alpha 255 is a shaded vehicle or
// object; any other alpha is the code of the ground surface (road, terrain, sky) that covers it,
// and its RGB the shadow's factor on it (255: unshadowed). ground: CV_8UC4 RGBA of W x H, each
// pixel the ground surface that covers its centre, shaded, its code in alpha. A ground sample
// takes its pixel's ground colour where the codes agree, else that of the neighbour in the
// sample's direction (then any neighbour) showing its surface: so a horizon or a road's edge is
// filtered over the samples as the vehicles' edges are. Returns CV_8UC3 BGR of W x H, each pixel
// the rounded mean of its ss x ss samples.
cv::Mat CompositeGround(const cv::Mat& samples, const cv::Mat& ground, int ss);

}  // namespace radcam::render
