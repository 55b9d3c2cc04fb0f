#include "radcam/train/model.h"

#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <thread>

#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/train/cascade.h"
#include "radcam/train/network.h"
#include "radcam/train/trainer.h"
#include "tensors.h"

namespace radcam::train {

namespace fs = std::filesystem;

struct CascadeModel::Impl {
  TrainOptions options;
  Normalisation norm;
  CalibNet coarse{nullptr}, fine{nullptr};
};

CascadeModel::CascadeModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CascadeModel::~CascadeModel() = default;
CascadeModel::CascadeModel(CascadeModel&&) noexcept = default;
CascadeModel& CascadeModel::operator=(CascadeModel&&) noexcept = default;

CascadeModel CascadeModel::Load(const std::string& folder, int threads) {
  const fs::path dir(folder);
  for (const char* f : {"train.yaml", "normalisation.yaml", "coarse.pt"}) {
    if (!fs::exists(dir / f)) throw Error(folder + ": not a radcam model folder (no " + f + ")");
  }
  auto impl = std::make_unique<Impl>();
  impl->options = LoadTrainOptions((dir / "train.yaml").string());
  ConfigDocument::FromFile((dir / "normalisation.yaml").string()).Read(&impl->norm);
  torch::set_num_threads(threads > 0 ? threads
                                     : static_cast<int>(std::thread::hardware_concurrency()));
  NetworkOptions no;
  no.width_px = impl->options.sample.width_px;
  no.height_px = impl->options.sample.height_px;
  no.dropout = impl->options.dropout;
  auto load = [&](const fs::path& p) {
    CalibNet net(no);
    LoadCheckpoint(net, p.string());
    net->eval();
    return net;
  };
  impl->coarse = load(dir / "coarse.pt");
  if (fs::exists(dir / "fine.pt")) impl->fine = load(dir / "fine.pt");
  return CascadeModel(std::move(impl));
}

bool CascadeModel::has_fine() const { return !impl_->fine.is_empty(); }
const SampleOptions& CascadeModel::sample() const { return impl_->options.sample; }

CascadeModel::Estimate CascadeModel::Run(const cv::Mat& image, const CameraModel& camera,
                                         const Eigen::Isometry3d& H_init,
                                         const std::vector<Eigen::Vector3d>& points) const {
  const SampleOptions& so = impl_->options.sample;
  const CameraModel net_camera = camera.Rescaled(so.width_px, so.height_px);
  cv::Mat small;
  cv::resize(image, small, cv::Size(so.width_px, so.height_px), 0, 0,
             image.cols >= so.width_px ? cv::INTER_AREA : cv::INTER_LINEAR);
  torch::NoGradGuard no_grad;
  auto predict = [&](CalibNet& net, const Eigen::Isometry3d& H) {
    torch::Tensor rgb = torch::empty({1, 3, so.height_px, so.width_px});
    torch::Tensor radar = torch::empty({1, 1, so.height_px, so.width_px});
    FillInputs(small, RadarImage(net_camera, H, points), impl_->norm, rgb[0], radar[0]);
    const torch::Tensor q = net->forward(rgb, radar).to(torch::kDouble);
    const Eigen::Quaterniond out(q[0][0].item<double>(), q[0][1].item<double>(),
                                 q[0][2].item<double>(), q[0][3].item<double>());
    return out.coeffs().norm() > 1e-12 ? out.normalized() : Eigen::Quaterniond::Identity();
  };
  Estimate e;
  e.q_coarse = predict(impl_->coarse, H_init);
  e.H_coarse = ApplyCorrection(e.q_coarse, H_init);
  e.H_fine = e.H_coarse;
  if (has_fine()) {
    e.q_fine = predict(impl_->fine, e.H_coarse);
    e.H_fine = ApplyCorrection(e.q_fine, e.H_coarse);
  }
  return e;
}

}  // namespace radcam::train
