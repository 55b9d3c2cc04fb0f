#include "radcam/train/model.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/memory.h"
#include "radcam/core/random.h"
#include "radcam/train/cascade.h"
#include "radcam/train/network.h"
#include "radcam/train/trainer.h"
#include "radcam_model_dir.h"
#include "tensors.h"

namespace radcam::train {

namespace fs = std::filesystem;

struct CascadeModel::Impl {
  TrainOptions options;
  Normalisation norm;
  CalibNet coarse{nullptr};
  std::vector<CalibNet> fine;  // the fine stages in order; empty for a coarse-only model
};

CascadeModel::CascadeModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CascadeModel::~CascadeModel() = default;
CascadeModel::CascadeModel(CascadeModel&&) noexcept = default;
CascadeModel& CascadeModel::operator=(CascadeModel&&) noexcept = default;

std::string ShippedModelDir() {
  const char* env = std::getenv("RADCAM_MODELS");
  return env && *env ? env : RADCAM_MODEL_DIR;
}

std::vector<std::string> ShippedModelNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(ShippedModelDir(), ec)) {
    if (entry.is_directory() && fs::exists(entry.path() / "card.yaml"))
      names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string ResolveModel(const std::string& name_or_folder) {
  if (fs::is_directory(name_or_folder)) return name_or_folder;
  const fs::path shipped = fs::path(ShippedModelDir()) / name_or_folder;
  if (name_or_folder.find('/') == std::string::npos && fs::is_directory(shipped))
    return shipped.string();
  std::string list;
  for (const std::string& n : ShippedModelNames()) list += (list.empty() ? "" : ", ") + n;
  throw Error("no model folder '" + name_or_folder + "' and no shipped model of that name (" +
              (list.empty() ? "none shipped in " + ShippedModelDir() : "shipped: " + list) +
              "; radcam models lists them)");
}

std::string StageWeightsFile(const std::string& folder, const std::string& stage) {
  const fs::path dir(folder);
  for (const char* ext : {".pt", ".f16.pt"}) {
    if (fs::exists(dir / (stage + ext))) return (dir / (stage + ext)).string();
  }
  return {};
}

std::uintmax_t PackModel(const std::string& folder, const std::string& out) {
  const fs::path dir(ResolveModel(folder)), to(out);
  const TrainOptions options = LoadTrainOptions((dir / "train.yaml").string());
  fs::create_directories(to);
  std::uintmax_t bytes = 0;
  for (const char* f : {"train.yaml", "normalisation.yaml"}) {
    fs::copy_file(dir / f, to / f, fs::copy_options::overwrite_existing);
    bytes += fs::file_size(to / f);
  }
  for (int k = 0; k <= options.fine_stages; ++k) {
    const std::string stage = k == 0 ? "coarse" : StageName(k);
    const std::string from = StageWeightsFile(dir.string(), stage);
    if (from.empty()) throw Error(folder + ": no " + stage + ".pt to pack (an unfinished model?)");
    CalibNet net(options.Network());
    LoadWeights(net, from);
    const fs::path file = to / (stage + ".f16.pt");
    SaveHalfPrecision(net, file.string());
    bytes += fs::file_size(file);
  }
  return bytes;
}

CascadeModel CascadeModel::Load(const std::string& name_or_folder, int threads,
                                const ComputeOptions& compute) {
  const std::string folder = ResolveModel(name_or_folder);
  const fs::path dir(folder);
  for (const char* f : {"train.yaml", "normalisation.yaml"}) {
    if (!fs::exists(dir / f)) throw Error(folder + ": not a radcam model folder (no " + f + ")");
  }
  if (StageWeightsFile(folder, "coarse").empty())
    throw Error(folder + ": not a radcam model folder (no coarse.pt or coarse.f16.pt)");
  KeepFreedMemoryForReuse();
  auto impl = std::make_unique<Impl>();
  impl->options = LoadTrainOptions((dir / "train.yaml").string());
  ConfigDocument::FromFile((dir / "normalisation.yaml").string()).Read(&impl->norm);
  torch::set_num_threads(threads > 0 ? threads : IdleCores());
  const NetworkOptions no = impl->options.Network();
  auto load = [&](const std::string& p) {
    CalibNet net(no);
    LoadWeights(net, p);
    net->eval();
    net->SetCompute(compute);
    net->FoldBatchNorm();
    return net;
  };
  impl->coarse = load(StageWeightsFile(folder, "coarse"));
  // A folder whose fine stage has not finished yet serves as a coarse-only model; one whose
  // later fine stages are missing must not pass for the cascade its train.yaml describes.
  if (!StageWeightsFile(folder, "fine").empty()) {
    for (int k = 1; k <= impl->options.fine_stages; ++k) {
      const std::string p = StageWeightsFile(folder, StageName(k));
      if (p.empty())
        throw Error(folder +
                    ": train.yaml has fine_stages: " + std::to_string(impl->options.fine_stages) +
                    " but there is no " + StageName(k) + ".pt" +
                    " (its training has not finished: radcam train " + "--resume continues it)");
      impl->fine.push_back(load(p));
    }
  }
  return CascadeModel(std::move(impl));
}

bool CascadeModel::has_fine() const { return !impl_->fine.empty(); }
int CascadeModel::fine_stages() const { return static_cast<int>(impl_->fine.size()); }
const SampleOptions& CascadeModel::sample() const { return impl_->options.sample; }
const Normalisation& CascadeModel::normalisation() const { return impl_->norm; }

CascadeModel::Estimate CascadeModel::Run(const cv::Mat& image, const CameraModel& camera,
                                         const Eigen::Isometry3d& H_init,
                                         const std::vector<Eigen::Vector3d>& points) const {
  return RunBatch({Input{&image, &camera, H_init, &points}}).front();
}

void CascadeModel::set_restart_pairs(int pairs) {
  if (pairs < 0) throw Error("restart pairs: " + std::to_string(pairs) + " (expected >= 0)");
  restart_pairs_ = pairs;
}

std::vector<CascadeModel::Estimate> CascadeModel::RunBatch(const std::vector<Input>& inputs,
                                                           int batch_size) const {
  std::vector<Estimate> out = RunPass(inputs, batch_size);
  if (restart_pairs_ > 0) out = Restart(inputs, std::move(out), batch_size);
  const SampleOptions& so = impl_->options.sample;
  for (std::size_t i = 0; i < out.size(); ++i) {
    Estimate& e = out[i];
    e.implied_decalibration =
        ImpliedDecalibration(e.H_fine.linear() * inputs[i].H_init.linear().transpose());
    e.within_trained_range =
        WithinRange(so.decalibration, e.implied_decalibration, trust_margin_deg_);
  }
  return out;
}

std::vector<CascadeModel::Estimate> CascadeModel::Restart(const std::vector<Input>& inputs,
                                                          std::vector<Estimate> first,
                                                          int batch_size) const {
  const SampleOptions& so = impl_->options.sample;
  DecalibrationOptions range = so.decalibration;
  range.translation_m = 0;  // the passes differ in rotation only, so their corrections average
  std::vector<Input> again;
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    DecalibrationSampler sampler(range, DeriveSeed(inputs[i].seed, Stream::kRestarts, 0));
    const CameraModel camera = inputs[i].camera->Rescaled(so.width_px, so.height_px);
    auto keeps_filter = [&](const Eigen::Isometry3d& H) {
      return ProjectedDetections(camera, H, *inputs[i].points) >= so.min_projected;
    };
    for (int k = 0; k < restart_pairs_; ++k) {
      for (int draw = 0; draw < so.max_draws; ++draw) {
        const Eigen::Isometry3d turn = sampler.Sample().Transform();
        const Eigen::Isometry3d there = turn * first[i].H_fine;
        const Eigen::Isometry3d back = turn.inverse() * first[i].H_fine;
        if (!keeps_filter(there) || !keeps_filter(back)) continue;
        for (const Eigen::Isometry3d& H : {there, back}) {
          again.push_back(inputs[i]);
          again.back().H_init = H;
          owner.push_back(i);
        }
        break;
      }
    }
  }
  const std::vector<Estimate> passes = RunPass(again, batch_size);
  // Every pass's result is a rotation of the input's H_init on the camera side, so averaging
  // those rotations averages the passes exactly.
  std::vector<std::vector<Eigen::Quaterniond>> coarse(inputs.size()), fine(inputs.size());
  auto correction = [&](std::size_t i, const Eigen::Isometry3d& H) {
    return Eigen::Quaterniond(H.linear() * inputs[i].H_init.linear().transpose());
  };
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    coarse[i].push_back(correction(i, first[i].H_coarse));
    fine[i].push_back(correction(i, first[i].H_fine));
  }
  for (std::size_t j = 0; j < passes.size(); ++j) {
    coarse[owner[j]].push_back(correction(owner[j], passes[j].H_coarse));
    fine[owner[j]].push_back(correction(owner[j], passes[j].H_fine));
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    Estimate& e = first[i];
    e.q_coarse = AverageRotations(coarse[i]);
    const Eigen::Quaterniond q_total = AverageRotations(fine[i]);
    e.q_fine = has_fine() ? (q_total * e.q_coarse.conjugate()).normalized()
                          : Eigen::Quaterniond::Identity();
    e.H_coarse = ApplyCorrection(e.q_coarse, inputs[i].H_init);
    e.H_fine = has_fine() ? ApplyCorrection(q_total, inputs[i].H_init) : e.H_coarse;
  }
  return first;
}

std::vector<CascadeModel::Estimate> CascadeModel::RunPass(const std::vector<Input>& inputs,
                                                          int batch_size) const {
  const SampleOptions& so = impl_->options.sample;
  const c10::InferenceMode inference;
  std::vector<Estimate> out(inputs.size());
  const int W = so.width_px, H = so.height_px;
  for (std::size_t begin = 0; begin < inputs.size(); begin += batch_size) {
    const std::size_t end = std::min(inputs.size(), begin + batch_size);
    const long B = static_cast<long>(end - begin);
    torch::Tensor rgb = EmptyImageBatch(B, H, W, impl_->coarse->compute().fast_paths);
    torch::Tensor radar = torch::empty({B, 1, H, W});
    std::vector<CameraModel> cameras;
    for (std::size_t i = begin; i < end; ++i) {
      const Input& in = inputs[i];
      cameras.push_back(in.camera->Rescaled(W, H));
      cv::Mat small;
      cv::resize(*in.image, small, cv::Size(W, H), 0, 0,
                 in.image->cols >= W ? cv::INTER_AREA : cv::INTER_LINEAR);
      int projected = 0;
      const cv::Mat r = RadarImage(cameras.back(), in.H_init, *in.points, &projected);
      FillInputs(small, r, projected, impl_->norm, rgb[i - begin], radar[i - begin]);
    }
    // The image tensor serves every stage; only the radar input is re-projected in between.
    auto predict = [&](CalibNet& net) {
      const torch::Tensor q = net->forward(rgb, radar).to(torch::kDouble).contiguous();
      auto a = q.accessor<double, 2>();
      std::vector<Eigen::Quaterniond> qs;
      for (long k = 0; k < B; ++k) {
        const Eigen::Quaterniond e(a[k][0], a[k][1], a[k][2], a[k][3]);
        qs.push_back(e.coeffs().norm() > 1e-12 ? e.normalized() : Eigen::Quaterniond::Identity());
      }
      return qs;
    };
    const auto coarse = predict(impl_->coarse);
    for (long k = 0; k < B; ++k) {
      Estimate& e = out[begin + k];
      e.q_coarse = coarse[k];
      e.H_coarse = ApplyCorrection(e.q_coarse, inputs[begin + k].H_init);
      e.H_fine = e.H_coarse;
    }
    for (std::size_t stage_index = 0; stage_index < impl_->fine.size(); ++stage_index) {
      for (long k = 0; k < B; ++k) {
        int projected = 0;
        const cv::Mat r =
            RadarImage(cameras[k], out[begin + k].H_fine, *inputs[begin + k].points, &projected);
        FillRadar(r, projected, impl_->norm, radar[k]);
      }
      const auto q = predict(impl_->fine[stage_index]);
      for (long k = 0; k < B; ++k) {
        Estimate& e = out[begin + k];
        e.q_fine = stage_index == 0 ? q[k] : (q[k] * e.q_fine).normalized();
        e.H_fine = ApplyCorrection(q[k], e.H_fine);
      }
    }
  }
  return out;
}

}  // namespace radcam::train
