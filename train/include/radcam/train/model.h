#pragma once

// A trained model folder (coarse.pt, fine.pt, normalisation.yaml, train.yaml) for inference:
// the cascade of docs/method.md on one frame. No torch in this header.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/rotation.h"
#include "radcam/train/compute.h"
#include "radcam/train/sample.h"

namespace radcam::train {

// How images and radar inputs are standardised (computed on the training set).
struct Normalisation {
  double mean[3] = {0, 0, 0}, stddev[3] = {1, 1, 1};  // per BGR channel, of pixel / 255
  double radar_scale = 1.0;                           // multiplies inverse depth (1 / metres)
  // 0: the radar input as the paper's, summed over the detections. > 0 (TrainOptions::
  // radar_per_detection): each sample's input also times this / its detections in the image, so
  // the embedding is an average per detection at this count (the training samples' mean).
  double radar_reference_detections = 0;
  // The share of the training frames whose detections were all flat (a 2D radar storing z = 0,
  // core/flat_radar.h), 0-1; -1: not recorded (models trained before 2026-12-25). A model that
  // saw none is given a flat frame's detections put back on their plane (eval, calibrate).
  double flat_radar_share = -1;
  // The factor of a sample's inverse depths with `projected` detections in the image.
  double RadarFactor(int projected) const {
    return radar_reference_detections > 0
               ? radar_scale * radar_reference_detections / std::max(1, projected)
               : radar_scale;
  }
  template <class A>
  void Serialize(A* a) {
    std::vector<double> m(mean, mean + 3), s(stddev, stddev + 3);
    a->Visit("mean_bgr", &m);
    a->Visit("std_bgr", &s);
    a->Visit("radar_scale", &radar_scale);
    a->Visit("radar_reference_detections", &radar_reference_detections);
    a->Visit("flat_radar_share", &flat_radar_share);
    for (int i = 0; i < 3 && m.size() == 3 && s.size() == 3; ++i) mean[i] = m[i], stddev[i] = s[i];
  }
};

// Shipped models (models/NAME, docs/models.md): trained cascades stored in half precision
// (coarse.f16.pt, fine.f16.pt, ...) with a card (card.yaml) saying what they were trained on and
// measured at. Wherever a model folder is taken, the name of a shipped model is too.
//   ShippedModelDir: $RADCAM_MODELS when set, else the source tree's models/.
std::string ShippedModelDir();
std::vector<std::string> ShippedModelNames();
// A model folder as it is, or a shipped model's folder; throws radcam::Error naming the shipped
// models when `name_or_folder` is neither.
std::string ResolveModel(const std::string& name_or_folder);
// A stage's weights in a model folder: STAGE.pt (trained) or STAGE.f16.pt (shipped); "" if none.
std::string StageWeightsFile(const std::string& folder, const std::string& stage);
// Writes `folder`'s cascade to `out` as a shipped model: its weights in half precision, its
// train.yaml and normalisation.yaml (the card is written by hand). Returns the bytes written.
std::uintmax_t PackModel(const std::string& folder, const std::string& out);

class CascadeModel {
 public:
  // `folder`: a model folder or a shipped model's name (ResolveModel); stage weights as STAGE.pt
  // or, shipped, STAGE.f16.pt. Throws radcam::Error naming the file that is missing or corrupt.
  // `compute` picks the paths
  // the networks run on, whatever the model was trained with: the fast fp32 paths by default
  // (bf16 is no faster at batch 1, bench/train, and moves estimates by ~0.02 deg).
  static CascadeModel Load(const std::string& folder, int threads = 0,
                           const ComputeOptions& compute = {true, Precision::kFloat32});
  ~CascadeModel();
  CascadeModel(CascadeModel&&) noexcept;
  CascadeModel& operator=(CascadeModel&&) noexcept;

  bool has_fine() const;
  int fine_stages() const;  // 0 for a coarse-only model
  const SampleOptions& sample() const;
  const Normalisation& normalisation() const;

  struct Estimate {
    Eigen::Quaterniond q_coarse = Eigen::Quaterniond::Identity();
    // The fine stages' correction: their product, last stage leftmost, when there are several.
    Eigen::Quaterniond q_fine = Eigen::Quaterniond::Identity();
    Eigen::Isometry3d H_coarse = Eigen::Isometry3d::Identity();  // after the coarse correction
    Eigen::Isometry3d H_fine = Eigen::Isometry3d::Identity();  // after all (= H_coarse if no fine)
    // The decalibration the whole correction (H_fine H_init^-1) undoes, degrees, and whether it
    // lies within the range the net was trained on, widened by trust_margin_deg(): outside it
    // the estimate is extrapolation (a net trained on +-10 deg once returned 150 deg of pan on
    // a vehicle rig) and must not be applied.
    TiltPanRoll implied_decalibration;
    bool within_trained_range = true;
  };
  // Degrees beyond the trained decalibration range that an estimate may imply and still be
  // trusted; 2 by default (the fine stage's typical error on its own station is ~1-3 deg).
  double trust_margin_deg() const { return trust_margin_deg_; }
  void set_trust_margin_deg(double degrees) { trust_margin_deg_ = degrees; }
  // Restarts; 0 pairs, the default, is the paper's single pass. With n pairs the cascade runs
  // 2n more times, from n rotations of its first estimate drawn from the trained decalibration
  // range and from their inverses (a pair whose either start leaves fewer than the filter's
  // detections in the image is drawn again, as in training), and the estimate is the rotation
  // average of all 2n + 1 passes, stage by stage. What one pass gets wrong for where it
  // started averages out, and in opposite pairs so does the part of a start that the net leaves
  // uncorrected (an axis it has not learnt would otherwise take on the restarts' own error); an
  // offset the net has for the station does not (docs/training.md, "Restarts").
  int restart_pairs() const { return restart_pairs_; }
  void set_restart_pairs(int pairs);
  // image: the frame as stored, described by `camera`; H_init the extrinsic to correct;
  // points: the frame's radar detections (radar frame). Re-projects between the stages.
  Estimate Run(const cv::Mat& image, const CameraModel& camera, const Eigen::Isometry3d& H_init,
               const std::vector<Eigen::Vector3d>& points) const;

  // Many samples at once, in batches through each network (several times faster per sample on
  // a CPU than one by one). The pointers must outlive the call.
  struct Input {
    const cv::Mat* image = nullptr;
    const CameraModel* camera = nullptr;
    Eigen::Isometry3d H_init = Eigen::Isometry3d::Identity();
    const std::vector<Eigen::Vector3d>* points = nullptr;
    std::uint64_t seed = 0;  // the restarts' draws: the same input and seed, the same estimate
  };
  std::vector<Estimate> RunBatch(const std::vector<Input>& inputs, int batch_size = 32) const;

 private:
  struct Impl;
  explicit CascadeModel(std::unique_ptr<Impl> impl);
  std::vector<Estimate> RunPass(const std::vector<Input>& inputs, int batch_size) const;
  std::vector<Estimate> Restart(const std::vector<Input>& inputs, std::vector<Estimate> first,
                                int batch_size) const;

  std::unique_ptr<Impl> impl_;
  double trust_margin_deg_ = 2.0;
  int restart_pairs_ = 0;
};

}  // namespace radcam::train
