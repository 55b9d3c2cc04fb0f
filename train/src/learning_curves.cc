#include "learning_curves.h"

#include <algorithm>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/csv.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/train/trainer.h"

namespace radcam::train {

namespace fs = std::filesystem;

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

}  // namespace radcam::train
