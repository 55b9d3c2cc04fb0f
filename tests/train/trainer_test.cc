#include "radcam/train/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <utility>

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/config.h"
#include "radcam/core/csv.h"
#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/random.h"
#include "radcam/core/rotation.h"
#include "radcam/train/cascade.h"
#include "radcam/train/model.h"
#include "radcam/train/network.h"

namespace radcam::train {
namespace {

namespace fs = std::filesystem;

class TrainerTest : public test::TempDirTest {
 protected:
  // A hand-made dataset: noise images and `points` radar detections ahead of the camera.
  std::string MakeDataset(const std::string& name, int frames, int points, std::uint64_t seed) {
    return test::MakeTinyDataset(dir_ / name, frames, points, seed);
  }
  TrainRequest Request(int epochs) {
    TrainRequest r;
    r.train_data = {MakeDataset("train", 12, 40, 1)};
    r.val_data = {MakeDataset("val", 6, 40, 2)};
    r.out = (dir_ / "model").string();
    r.options.epochs = epochs;
    r.options.batch_size = 4;
    r.options.threads = 1;
    r.options.sample.width_px = 64;
    r.options.sample.height_px = 40;
    return r;
  }
  static std::vector<std::string> Column(const fs::path& csv, const std::string& name) {
    const CsvTable t = CsvTable::Read(csv.string());
    std::vector<std::string> out;
    for (std::size_t r = 0; r < t.rows(); ++r) out.push_back(t.Text(r, t.Column(name)));
    return out;
  }
  // The first frame of `dataset` and its true extrinsic decalibrated by `angles` (degrees).
  struct FrameInput {
    cv::Mat image;
    CameraModel camera;
    std::vector<Eigen::Vector3d> points;
    Eigen::Isometry3d H;
  };
  static FrameInput DecalibratedFirstFrame(const std::string& dataset, const TiltPanRoll& angles) {
    const Dataset d = Dataset::Open(dataset);
    const FrameEntry& f = d.frames()[0];
    FrameInput in{d.ReadImage(f), d.rig(0).camera.Model(), {}, {}};
    for (const auto& p : d.ReadRadar(f)) in.points.push_back(p.position_m);
    Decalibration dec;
    dec.angles = angles;
    in.H = Decalibrate(dec, Eigen::Isometry3d(d.rig(0).T_camera_radar));
    return in;
  }
  // The progress lines of training `r`.
  static std::vector<std::string> TrainLines(const TrainRequest& r) {
    std::vector<std::string> lines;
    Train(r, [&](const std::string& l) { lines.push_back(l); });
    return lines;
  }
  // Whether a line says the divergence guard took (0-based) `epoch` back; `why` starts its reason.
  static bool SaysDiverged(const std::vector<std::string>& lines, int epoch,
                           const std::string& why = "") {
    const std::string said = "coarse: epoch " + std::to_string(epoch + 1) + " diverged" +
                             (why.empty() ? "" : " (" + why);
    for (const auto& l : lines)
      if (l.rfind(said, 0) == 0) return true;
    return false;
  }
  // `r` (at `out`) trained for `epochs` epochs, then resumed for one more with `change` applied to
  // its options: the resumed run's lines.
  static std::vector<std::string> StoppedThenResumed(
      TrainRequest r, const fs::path& out, int epochs,
      const std::function<void(TrainOptions*)>& change) {
    r.out = out.string();
    r.options.epochs = epochs;
    Train(r, [](const std::string&) {});
    r.options.epochs = epochs + 1;
    change(&r.options);
    r.resume = true;
    return TrainLines(r);
  }
  // The mean detections in the image of the "samples: N for training (M detections ...)" line of
  // `lines`, and the line; -1 without it.
  static std::pair<double, std::string> MeanDetections(const std::vector<std::string>& lines) {
    for (const std::string& l : lines) {
      const std::size_t open = l.find('(');
      if (l.rfind("samples: ", 0) == 0 && open != std::string::npos)
        return {std::stod(l.substr(open + 1)), l};
    }
    return {-1, ""};
  }
  // Trains `r` until a line starting with `at` is logged and stops it there, as a session's end
  // kills a run: nothing after that line runs. Whether such a line came.
  static bool TrainUntil(const TrainRequest& r, const std::string& at) {
    struct Killed {};
    try {
      Train(r, [&](const std::string& l) {
        if (l.rfind(at, 0) == 0) throw Killed{};
      });
    } catch (const Killed&) {
      return true;
    }
    return false;
  }
  static bool HasLine(const std::vector<std::string>& lines, const std::string& part) {
    for (const auto& l : lines)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
  static std::string ErrorOf(const TrainRequest& r) {
    try {
      Train(r, [](const std::string&) {});
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(TrainerTest, CascadeWritesTheModelFolder) {
  TrainRequest r = Request(2);
  std::vector<std::string> lines;
  const auto summaries = Train(r, [&](const std::string& l) { lines.push_back(l); });
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0].stage, "coarse");
  EXPECT_EQ(summaries[1].stage, "fine");
  EXPECT_EQ(summaries[0].train_samples, 12);
  for (const char* f :
       {"coarse.pt", "fine.pt", "train.yaml", "normalisation.yaml", "learning_curves.png",
        "coarse/log.csv", "fine/log.csv", "coarse/last.pt", "coarse/optimizer.pt"}) {
    EXPECT_TRUE(fs::exists(fs::path(r.out) / f)) << f;
  }
  EXPECT_EQ(Column(fs::path(r.out) / "coarse/log.csv", "epoch"),
            (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(Column(fs::path(r.out) / "fine/log.csv", "epoch"),
            (std::vector<std::string>{"1", "2"}));
  bool epoch_line = false;
  for (const auto& l : lines) epoch_line = epoch_line || l.rfind("coarse epoch 2/2:", 0) == 0;
  EXPECT_TRUE(epoch_line);
  // The config written beside the weights reads back.
  EXPECT_EQ(LoadTrainOptions((fs::path(r.out) / "train.yaml").string()).sample.width_px, 64);
}

// A divergence guard set to take any epoch worse than the best as a divergence: after such an
// epoch the stage is back at the best epoch's weights (last.pt equals best.pt) and optimiser
// state, with the learning rate reduced; the log says so. The default (2) leaves ordinary
// fluctuations alone.
TEST_F(TrainerTest, ADivergedEpochGoesBackToTheBestWeights) {
  TrainRequest r = Request(8);
  // Ten times the default rate, so that some epoch is worse than the best on any CPU (at the
  // default rate the tiny set's validation loss can fall 8 epochs in a row).
  r.options.learning_rate = 0.02;
  r.options.divergence_factor = 1.0000001;
  r.options.training_divergence_factor = 0;  // the training-loss guard has its own test
  r.stage = Stage::kCoarse;
  const std::vector<std::string> lines = TrainLines(r);
  const fs::path dir = fs::path(r.out) / "coarse";
  const auto loss = Column(dir / "log.csv", "val_loss"), lr = Column(dir / "log.csv", "lr");
  // The first epoch after the first improvement that was not one.
  double best = std::stod(loss[0]);
  int diverged = -1;
  for (std::size_t e = 1; e < loss.size() && diverged < 0; ++e) {
    if (std::stod(loss[e]) > 1.0000001 * best) diverged = static_cast<int>(e);
    best = std::min(best, std::stod(loss[e]));
  }
  ASSERT_GE(diverged, 1) << "no epoch was worse than the best: the test needs one";
  EXPECT_DOUBLE_EQ(std::stod(lr[diverged]), 0.02 * 0.2);  // reduced at once
  EXPECT_TRUE(SaysDiverged(lines, diverged));
  EXPECT_TRUE(fs::exists(dir / "best_optimizer.pt"));
  // The same run stopped right after that epoch (training is reproducible on one thread) ends
  // with the best epoch's weights in last.pt.
  TrainRequest stop = r;
  stop.out = (dir_ / "stop").string();
  stop.options.epochs = diverged + 1;
  Train(stop, [](const std::string&) {});
  CalibNet a(r.options.Network()), b(r.options.Network());
  LoadCheckpoint(a, (fs::path(stop.out) / "coarse" / "last.pt").string());
  LoadCheckpoint(b, (fs::path(stop.out) / "coarse" / "best.pt").string());
  for (std::size_t i = 0; i < a->parameters().size(); ++i)
    EXPECT_TRUE(torch::equal(a->parameters()[i], b->parameters()[i])) << i;
  // Resumed, it does not take that epoch back a second time (nor cut the rate again).
  stop.options.epochs = diverged + 2;
  stop.resume = true;
  EXPECT_FALSE(SaysDiverged(TrainLines(stop), diverged));
  // Off, the same run keeps its full learning rate through that epoch.
  TrainRequest off = Request(8);
  off.options.learning_rate = r.options.learning_rate;
  off.out = (dir_ / "off").string();
  off.stage = Stage::kCoarse;
  off.options.divergence_factor = 0;
  off.options.training_divergence_factor = 0;
  Train(off, [](const std::string&) {});
  EXPECT_EQ(Column(fs::path(off.out) / "coarse" / "log.csv", "lr")[diverged], "0.02");
  // A run stopped after that epoch with the guard off goes back when resumed with it on.
  EXPECT_TRUE(
      SaysDiverged(StoppedThenResumed(off, dir_ / "later", diverged + 1,
                                      [](TrainOptions* o) { o->divergence_factor = 1.0000001; }),
                   diverged));
  std::string why;
  r.options.divergence_factor = 0.5;
  EXPECT_FALSE(r.options.IsValid(&why));
  EXPECT_EQ(why, "train.divergence_factor must be 0 (off) or > 1, got 0.5");
}

// A stage that starts from existing weights and diverges in its first epoch (the perspectives
// fine stage of 2026-12-21: 93.97 deg after epoch 1, from a coarse stage at 3.36 deg) goes back
// to the weights it started from: before this, the guard had no reference until an epoch
// improved, and the diverged weights became the stage's "best". Here every epoch diverges (a
// learning rate of 0.5), so the stage ends with its starting weights, bit for bit.
TEST_F(TrainerTest, AStageThatDivergesFromItsStartingWeightsGoesBackToThem) {
  TrainRequest a = Request(2);
  a.stage = Stage::kCoarse;
  Train(a, [](const std::string&) {});
  TrainRequest b = a;
  b.out = (dir_ / "tuned").string();
  b.init_from = a.out;
  b.options.epochs = 2;
  b.options.learning_rate = 0.5;
  b.options.divergence_factor = 1.0000001;
  b.options.training_divergence_factor = 0;
  const std::vector<std::string> lines = TrainLines(b);
  bool reference = false, back = false, kept = false;
  for (const auto& l : lines) {
    reference = reference || l.rfind("coarse: starting weights (", 0) == 0;
    back = back || (l.rfind("coarse: epoch 1 diverged (validation loss ", 0) == 0 &&
                    l.find("that of the weights it started from") != std::string::npos &&
                    l.find("back to the stage's starting weights") != std::string::npos);
    kept = kept || l == "coarse: no epoch improved on its starting weights; keeping them";
  }
  EXPECT_TRUE(reference);
  EXPECT_TRUE(back);
  EXPECT_TRUE(kept);
  CalibNet start(b.options.Network()), end(b.options.Network());
  LoadCheckpoint(start, (fs::path(a.out) / "coarse.pt").string());
  LoadCheckpoint(end, (fs::path(b.out) / "coarse.pt").string());
  for (std::size_t i = 0; i < start->parameters().size(); ++i)
    EXPECT_TRUE(torch::equal(start->parameters()[i], end->parameters()[i])) << i;
  // The learning rate was cut at each divergence.
  EXPECT_EQ(Column(fs::path(b.out) / "coarse" / "log.csv", "lr"),
            (std::vector<std::string>{"0.1", "0.02"}));
}

// The training-loss guard: an epoch whose training loss rose above the lowest before it while the
// validation loss did not improve goes back too, with the validation guard off; earlier epochs,
// including any whose training loss rose while the validation improved, are left alone; a
// resumed run applies it to the epoch it stopped after.
TEST_F(TrainerTest, ATrainingLossSpikeGoesBackWhereTheValidationDidNotImprove) {
  TrainRequest off = Request(8);
  off.options.learning_rate = 0.02;  // as above: a bumpy training loss on any CPU
  off.options.divergence_factor = 0;
  off.options.training_divergence_factor = 0;
  off.stage = Stage::kCoarse;
  Train(off, [](const std::string&) {});
  const fs::path off_log = fs::path(off.out) / "coarse" / "log.csv";
  const auto train = Column(off_log, "train_loss"), val = Column(off_log, "val_loss");
  double lowest = std::stod(train[0]), best = std::stod(val[0]);
  int diverged = -1;
  for (std::size_t e = 1; e < train.size() && diverged < 0; ++e) {
    if (std::stod(train[e]) > 1.0000001 * lowest && std::stod(val[e]) >= best)
      diverged = static_cast<int>(e);
    lowest = std::min(lowest, std::stod(train[e]));
    best = std::min(best, std::stod(val[e]));
  }
  ASSERT_GE(diverged, 1) << "no epoch's training loss rose without a better validation";

  TrainRequest r = off;
  r.out = (dir_ / "guarded").string();
  r.options.training_divergence_factor = 1.0000001;
  const std::vector<std::string> lines = TrainLines(r);
  const fs::path log = fs::path(r.out) / "coarse" / "log.csv";
  const auto lr = Column(log, "lr");
  for (int e = 0; e < diverged; ++e) EXPECT_EQ(lr[e], "0.02") << "epoch " << e + 1;
  EXPECT_DOUBLE_EQ(std::stod(lr[diverged]), 0.02 * 0.2);
  EXPECT_EQ(Column(log, "train_loss")[diverged], train[diverged]);  // the same epoch, then back
  EXPECT_TRUE(SaysDiverged(lines, diverged, "training loss"));
  // A run stopped right after that epoch with the guard off goes back when resumed with it on:
  // the lowest training loss before it comes from the log.
  EXPECT_TRUE(SaysDiverged(
      StoppedThenResumed(off, dir_ / "later", diverged + 1,
                         [](TrainOptions* o) { o->training_divergence_factor = 1.0000001; }),
      diverged, "training loss"));
  std::string why;
  r.options.training_divergence_factor = 0.9;
  EXPECT_FALSE(r.options.IsValid(&why));
  EXPECT_EQ(why, "train.training_divergence_factor must be 0 (off) or > 1, got 0.9");
}

// camera_turn_deg changes the training frames (the run is deterministic, so an untouched one
// would log the same training loss) and is recorded with the model; validation stays as it was.
TEST_F(TrainerTest, CameraTurnsChangeTheTrainingFrames) {
  TrainRequest plain = Request(1);
  plain.stage = Stage::kCoarse;
  plain.out = (dir_ / "plain").string();
  Train(plain, [](const std::string&) {});
  TrainRequest turned = plain;
  turned.out = (dir_ / "turned").string();
  turned.options.camera_turn_deg = {3, 3, 1};
  Train(turned, [](const std::string&) {});
  TrainRequest again = turned;
  again.out = (dir_ / "again").string();
  Train(again, [](const std::string&) {});
  const auto log = [](const TrainRequest& r) { return fs::path(r.out) / "coarse/log.csv"; };
  EXPECT_NE(Column(log(turned), "train_loss"), Column(log(plain), "train_loss"));
  EXPECT_EQ(Column(log(again), "train_loss"), Column(log(turned), "train_loss"));  // seeded
  EXPECT_EQ(LoadTrainOptions((fs::path(turned.out) / "train.yaml").string()).camera_turn_deg,
            (std::vector<double>{3, 3, 1}));
  std::string why;
  turned.options.camera_turn_deg = {3, -1, 0};
  EXPECT_FALSE(turned.options.IsValid(&why));
  EXPECT_EQ(why, "train.camera_turn_deg must be in [0, 20] degrees, got -1");
  turned.options.camera_turn_deg = {3, 3};
  EXPECT_FALSE(turned.options.IsValid(&why));
  EXPECT_EQ(why, "train.camera_turn_deg must be [tilt, pan, roll], got 2 values");
}

// detection_dropout thins each training sample's detections (the log's mean count falls, the
// sample count and the validation samples stay), through the fine stage too, seeded; it is
// recorded with the model and refused outside [0, 1).
TEST_F(TrainerTest, DetectionDropoutThinsTheTrainingSamplesOnly) {
  TrainRequest plain = Request(1);
  plain.out = (dir_ / "plain").string();
  TrainRequest thinned = plain;
  thinned.out = (dir_ / "thinned").string();
  thinned.options.detection_dropout = 0.6;
  TrainRequest again = thinned;
  again.out = (dir_ / "again").string();
  // "samples: N for training (M detections in the image on average...), V for validation"
  const auto count_of = [](const std::string& line, const std::string& what) {
    const std::size_t end = line.find(what);
    const std::size_t begin = line.rfind(' ', end - 2) + 1;
    return std::stol(line.substr(begin, end - begin));
  };
  const auto [p_mean, p] = MeanDetections(TrainLines(plain));
  const auto [t_mean, t] = MeanDetections(TrainLines(thinned));
  ASSERT_FALSE(p.empty());
  ASSERT_FALSE(t.empty());
  EXPECT_NE(t.find("after detection_dropout"), std::string::npos) << t;
  // 40 detections per frame, each dropped with probability U(0, 0.6): ~30 % fewer on average.
  EXPECT_LT(t_mean, 0.85 * p_mean) << p << "\n" << t;
  EXPECT_GT(t_mean, 0.5 * p_mean) << p << "\n" << t;
  EXPECT_EQ(count_of(t, " for training"), count_of(p, " for training"));
  EXPECT_EQ(count_of(t, " for validation"), count_of(p, " for validation"));
  Train(again, [](const std::string&) {});
  for (const char* stage : {"coarse", "fine"}) {
    const auto log = [&](const TrainRequest& r) {
      return Column(fs::path(r.out) / stage / "log.csv", "train_loss");
    };
    EXPECT_NE(log(thinned), log(plain)) << stage;
    EXPECT_EQ(log(again), log(thinned)) << stage;  // seeded
  }
  EXPECT_EQ(LoadTrainOptions((fs::path(thinned.out) / "train.yaml").string()).detection_dropout,
            0.6);
  std::string why;
  thinned.options.detection_dropout = 1;
  EXPECT_FALSE(thinned.options.IsValid(&why));
  EXPECT_EQ(why, "train.detection_dropout must be in [0, 1) (the largest share dropped), got 1");
}

// The share of training frames a flat radar stored (z = 0) goes with the model, the frames it
// was last trained on: eval and calibrate put a flat frame's detections back on their plane for
// a model that saw none.
TEST_F(TrainerTest, TheShareOfFlatFramesGoesWithTheModel) {
  for (const bool flat : {false, true}) {
    TrainRequest r = Request(1);
    if (flat) {  // the same frames, every detection stored with z = 0
      const Dataset d = Dataset::Open(r.train_data);
      DatasetInfo info = d.info();
      info.fingerprint += "-flat";
      DatasetWriter w((dir_ / "train-flat").string(), info);
      for (const RigRecord& rig : d.info().rigs) w.PutRig(rig);
      for (const FrameEntry& e : d.frames()) {
        std::vector<RadarRecord> radar = d.ReadRadar(e);
        for (RadarRecord& x : radar) x.position_m.z() = 0;
        w.WriteFrame(e, d.ReadImage(e), radar, nullptr);
      }
      r.train_data = {(dir_ / "train-flat").string()};
      r.init_from = (dir_ / "plane").string();  // fine-tuned from the model that saw none
    }
    r.out = (dir_ / (flat ? "flat" : "plane")).string();
    Train(r, [](const std::string&) {});
    Normalisation n;
    ConfigDocument::FromFile((fs::path(r.out) / "normalisation.yaml").string()).Read(&n);
    EXPECT_EQ(n.flat_radar_share, flat ? 1 : 0);
    EXPECT_EQ(CascadeModel::Load(r.out, 1).normalisation().flat_radar_share, flat ? 1 : 0);
  }
}

// radar_per_detection stores the training samples' mean count as the reference, and inference
// scales each input by reference / its detections in the image: at a reference equal to a
// frame's count its coarse estimate is the summed model's, at twice the count it is not.
TEST_F(TrainerTest, RadarPerDetectionScalesEachInputByTheReferenceOverItsCount) {
  TrainRequest averaged = Request(1);
  averaged.options.radar_per_detection = true;
  averaged.out = (dir_ / "averaged").string();
  const auto [mean, samples] = MeanDetections(TrainLines(averaged));
  ASSERT_FALSE(samples.empty());
  Normalisation n;
  ConfigDocument::FromFile((fs::path(averaged.out) / "normalisation.yaml").string()).Read(&n);
  EXPECT_NEAR(n.radar_reference_detections, mean, 0.051) << samples;
  EXPECT_TRUE(
      LoadTrainOptions((fs::path(averaged.out) / "train.yaml").string()).radar_per_detection);

  TrainRequest summed = Request(1);
  summed.out = (dir_ / "summed").string();
  Train(summed, [](const std::string&) {});
  const FrameInput in = DecalibratedFirstFrame(summed.val_data.front(), {2, -3, 1});
  int projected = 0;
  RadarImage(in.camera.Rescaled(64, 40), in.H, in.points, &projected);
  ASSERT_GT(projected, 0);
  const auto coarse_with_reference = [&](double reference) {
    const fs::path norm_file = fs::path(summed.out) / "normalisation.yaml";
    Normalisation m;
    ConfigDocument::FromFile(norm_file.string()).Read(&m);
    EXPECT_EQ(m.radar_reference_detections, 0);  // the summed model's
    m.radar_reference_detections = reference;
    const fs::path copy = dir_ / ("reference-" + std::to_string(reference));
    fs::create_directories(copy);
    for (const char* f : {"train.yaml", "coarse.pt", "fine.pt"})
      fs::copy_file(fs::path(summed.out) / f, copy / f, fs::copy_options::overwrite_existing);
    WriteFileAtomically((copy / "normalisation.yaml").string(), ToYaml(m));
    return CascadeModel::Load(copy.string(), 1).Run(in.image, in.camera, in.H, in.points).q_coarse;
  };
  const Eigen::Quaterniond plain =
      CascadeModel::Load(summed.out, 1).Run(in.image, in.camera, in.H, in.points).q_coarse;
  EXPECT_LT((coarse_with_reference(projected).coeffs() - plain.coeffs()).norm(), 1e-6);
  EXPECT_GT((coarse_with_reference(2.0 * projected).coeffs() - plain.coeffs()).norm(), 1e-6);
}

TEST_F(TrainerTest, ResumedRunContinuesAtTheNextEpoch) {
  TrainRequest r = Request(2);
  r.stage = Stage::kCoarse;
  Train(r, [](const std::string&) {});
  const auto first_losses = Column(fs::path(r.out) / "coarse/log.csv", "train_loss");
  r.options.epochs = 4;
  r.resume = true;
  std::vector<std::string> lines;
  Train(r, [&](const std::string& l) { lines.push_back(l); });
  EXPECT_EQ(Column(fs::path(r.out) / "coarse/log.csv", "epoch"),
            (std::vector<std::string>{"1", "2", "3", "4"}));
  const auto losses = Column(fs::path(r.out) / "coarse/log.csv", "train_loss");
  EXPECT_EQ(losses[0], first_losses[0]);  // the first epochs are kept, not redone
  EXPECT_EQ(losses[1], first_losses[1]);
  bool resumed = false;
  for (const auto& l : lines) resumed = resumed || l == "coarse: resuming after epoch 2";
  EXPECT_TRUE(resumed);
}

// The same command again on a folder that holds a run of the same configuration continues it
// (a session that ended hard loses nothing when its command is run again): nothing is redone.
// A run of another configuration is refused, naming train.yaml's first differing line, not
// overwritten.
TEST_F(TrainerTest, TheSameCommandAgainResumesItsRunAndAnotherConfigurationIsRefused) {
  TrainRequest r = Request(1);
  Train(r, [](const std::string&) {});
  const auto coarse = Column(fs::path(r.out) / "coarse/log.csv", "train_loss");
  const auto fine = Column(fs::path(r.out) / "fine/log.csv", "train_loss");
  std::vector<std::string> lines;
  Train(r, [&](const std::string& l) { lines.push_back(l); });
  EXPECT_NE(std::find(lines.begin(), lines.end(),
                      "resuming the unfinished run in " + r.out + " (the same configuration)"),
            lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "coarse: resuming after epoch 1"), lines.end());
  EXPECT_EQ(Column(fs::path(r.out) / "coarse/log.csv", "train_loss"), coarse);
  EXPECT_EQ(Column(fs::path(r.out) / "fine/log.csv", "train_loss"), fine);
  r.options.learning_rate = 0.01;
  const std::string refused = ErrorOf(r);
  EXPECT_NE(
      refused.find(r.out + " holds a run of another configuration (" + r.out + "/train.yaml:"),
      std::string::npos)
      << refused;
  EXPECT_NE(refused.find("'learning_rate: 0.002', this run: 'learning_rate: 0.01'"),
            std::string::npos)
      << refused;
  EXPECT_EQ(Column(fs::path(r.out) / "coarse/log.csv", "train_loss"), coarse);  // untouched
}

// A run ended hard inside an epoch resumes from its last checkpoint there (the place in the
// epoch's order, the weights, the optimiser and the dropout's random state) and ends bit for bit
// where the uninterrupted run ends; the checkpoint is gone once its epoch is done.
TEST_F(TrainerTest, ARunKilledInsideAnEpochResumesThereAndEndsAsTheUninterruptedOne) {
  TrainRequest a = Request(2);
  a.stage = Stage::kCoarse;
  a.options.checkpoint_minutes = 0;
  Train(a, [](const std::string&) {});
  TrainRequest b = a;
  b.out = (dir_ / "killed").string();
  b.options.checkpoint_minutes = 1e-9;  // after every batch
  ASSERT_TRUE(TrainUntil(b, "coarse epoch 2/2: checkpoint after 4 of 12 samples"));
  const fs::path stage = fs::path(b.out) / "coarse";
  ASSERT_TRUE(fs::exists(stage / "partial.yaml"));
  EXPECT_TRUE(fs::exists(stage / "partial-2-4-weights.pt"));
  b.resume = true;
  const std::vector<std::string> lines = TrainLines(b);
  EXPECT_TRUE(HasLine(lines, "coarse epoch 2: resuming after 4 of its 12 samples")) << lines[0];
  EXPECT_FALSE(HasLine(lines, "coarse epoch 1/2: train loss"));  // epoch 1 is not trained again
  EXPECT_EQ(Column(stage / "log.csv", "train_loss"),
            Column(fs::path(a.out) / "coarse/log.csv", "train_loss"));
  EXPECT_EQ(Column(stage / "log.csv", "val_loss"),
            Column(fs::path(a.out) / "coarse/log.csv", "val_loss"));
  CalibNet x(a.options.Network()), y(a.options.Network());
  LoadCheckpoint(x, (fs::path(a.out) / "coarse.pt").string());
  LoadCheckpoint(y, (fs::path(b.out) / "coarse.pt").string());
  for (std::size_t i = 0; i < x->parameters().size(); ++i)
    EXPECT_TRUE(torch::equal(x->parameters()[i], y->parameters()[i])) << i;
  EXPECT_FALSE(fs::exists(stage / "partial.yaml"));
  for (const auto& entry : fs::directory_iterator(stage))
    EXPECT_NE(entry.path().filename().string().rfind("partial-", 0), 0u) << entry.path();
  std::string why;
  b.options.checkpoint_minutes = -1;
  EXPECT_FALSE(b.options.IsValid(&why));
  EXPECT_EQ(why,
            "train.checkpoint_minutes must be >= 0 (0: at the end of each epoch only), got -1");
}

// A run begun by a radcam without a key today's has (its train.yaml lacks it), or with other
// threads or checkpoints, is the same configuration: the same command continues it.
TEST_F(TrainerTest, ARunFromBeforeANewKeyOrOnOtherThreadsIsTheSameConfiguration) {
  TrainRequest r = Request(1);
  Train(r, [](const std::string&) {});
  const fs::path yaml = fs::path(r.out) / "train.yaml";
  std::string text = ReadWholeFile(yaml.string());
  const std::size_t at = text.find("checkpoint_minutes: ");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) + 1 - at);
  WriteFileAtomically(yaml.string(), text);
  r.options.threads = 2;
  r.options.checkpoint_minutes = 5;
  const std::vector<std::string> lines = TrainLines(r);
  EXPECT_TRUE(
      HasLine(lines, "resuming the unfinished run in " + r.out + " (the same configuration)"));
}

// After freeze_rgb_after_epochs the MobileNet and MlpConv weights and batch-norm statistics stay
// as they were, while the embeddings and the head go on training; a resumed run freezes again.
TEST_F(TrainerTest, FrozenRgbStreamStaysAsItWasAfterTheEndToEndEpochs) {
  TrainRequest r = Request(1);
  r.stage = Stage::kCoarse;
  Train(r, [](const std::string&) {});
  CalibNet after_one(NetworkOptions{64, 40, 0.5});
  LoadCheckpoint(after_one, (fs::path(r.out) / "coarse/last.pt").string());
  r.options.epochs = 3;
  r.options.freeze_rgb_after_epochs = 1;
  r.resume = true;
  std::vector<std::string> lines;
  Train(r, [&](const std::string& l) { lines.push_back(l); });
  CalibNet after_three(NetworkOptions{64, 40, 0.5});
  LoadCheckpoint(after_three, (fs::path(r.out) / "coarse/last.pt").string());
  auto same = [](torch::nn::Module& a, torch::nn::Module& b) {
    const auto pa = a.named_parameters(), pb = b.named_parameters();
    const auto ba = a.named_buffers(), bb = b.named_buffers();
    bool equal = true;
    for (const auto& p : pa) equal = equal && torch::equal(p.value(), pb[p.key()]);
    for (const auto& p : ba) equal = equal && torch::equal(p.value(), bb[p.key()]);
    return equal;
  };
  EXPECT_TRUE(same(*after_one->backbone, *after_three->backbone));
  EXPECT_TRUE(same(*after_one->mlpconv, *after_three->mlpconv));
  EXPECT_FALSE(same(*after_one->head, *after_three->head));
  EXPECT_FALSE(same(*after_one->radar_embedding, *after_three->radar_embedding));
  int frozen_lines = 0;
  for (const auto& l : lines)
    frozen_lines += l.find("coarse: RGB stream frozen after epoch 1") != std::string::npos;
  EXPECT_EQ(frozen_lines, 1) << "the features are cached once, not every epoch";
  EXPECT_EQ(Column(fs::path(r.out) / "coarse/log.csv", "epoch"),
            (std::vector<std::string>{"1", "2", "3"}));
  r.options.freeze_rgb_after_epochs = -1;
  EXPECT_EQ(ErrorOf(r), "train.freeze_rgb_after_epochs must be >= 0 (0: never), got -1");
}

// A frozen epoch that diverges goes back to weights from before the freeze when the best epoch
// was an earlier end-to-end one: its RGB stream is another than the one the features came
// from, so they are computed again from it and the stage trains on with that epoch's stream.
TEST_F(TrainerTest, ARollBackPastTheFreezeCachesTheFeaturesAgain) {
  TrainRequest r = Request(1);
  r.stage = Stage::kCoarse;
  r.options.learning_rate = 0.02;  // a bumpy validation loss on any CPU, as in the tests above
  r.options.divergence_factor = 0;
  r.options.training_divergence_factor = 0;
  // The first freeze point F (2..8) at which the guard can be set to take back the first frozen
  // epoch and nothing before it: the best of epochs 1..F is before F, and epoch F + 1 is worse
  // than every epoch after the best.
  int freeze = 0, best_epoch = 0;
  double factor = 0;
  for (int f = 2; f <= 8 && freeze == 0; ++f) {
    TrainRequest probe = r;
    probe.out = (dir_ / ("probe" + std::to_string(f))).string();
    probe.options.freeze_rgb_after_epochs = f;
    probe.options.epochs = f + 1;
    Train(probe, [](const std::string&) {});
    std::vector<double> val;
    for (const auto& v : Column(fs::path(probe.out) / "coarse/log.csv", "val_loss"))
      val.push_back(std::stod(v));
    const auto best = std::min_element(val.begin(), val.begin() + f);
    const int b = static_cast<int>(best - val.begin()) + 1;
    if (b == f) continue;
    const double after = *std::max_element(best + 1, val.begin() + f) / *best;
    const double frozen = val[f] / *best;
    if (frozen <= std::max(1.0, after) * 1.001) continue;
    freeze = f, best_epoch = b, factor = (std::max(1.0, after) + frozen) / 2;
  }
  ASSERT_GT(freeze, 0) << "no freeze point in 2..8 had a worse first frozen epoch";

  TrainRequest guarded = r;
  guarded.out = (dir_ / "guarded").string();
  guarded.options.freeze_rgb_after_epochs = freeze;
  guarded.options.epochs = freeze + 2;
  guarded.options.divergence_factor = factor;
  const std::vector<std::string> lines = TrainLines(guarded);
  std::vector<std::size_t> frozen_at;
  std::size_t diverged_at = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find("coarse: RGB stream frozen after epoch") == 0) frozen_at.push_back(i);
    if (SaysDiverged({lines[i]}, freeze)) diverged_at = i;
  }
  ASSERT_LT(diverged_at, lines.size()) << "epoch " << freeze + 1 << " was not taken back";
  EXPECT_NE(lines[diverged_at].find("back to epoch " + std::to_string(best_epoch) + "'s weights"),
            std::string::npos)
      << lines[diverged_at];
  EXPECT_NE(lines[diverged_at].find("its features are cached again"), std::string::npos)
      << lines[diverged_at];
  // Cached at the freeze, and again after the roll-back (computed: the stream is another).
  ASSERT_EQ(frozen_at.size(), 2u);
  EXPECT_LT(frozen_at[0], diverged_at);
  EXPECT_GT(frozen_at[1], diverged_at);
  EXPECT_NE(lines[frozen_at[1]].find("computed"), std::string::npos) << lines[frozen_at[1]];

  // The stage ends with the best epoch's RGB stream: the same run stopped at that epoch.
  TrainRequest upto = r;
  upto.out = (dir_ / "upto").string();
  upto.options.freeze_rgb_after_epochs = freeze;
  upto.options.epochs = best_epoch;
  Train(upto, [](const std::string&) {});
  CalibNet at_best(r.options.Network()), last(r.options.Network());
  LoadCheckpoint(at_best, (fs::path(upto.out) / "coarse/last.pt").string());
  LoadCheckpoint(last, (fs::path(guarded.out) / "coarse/last.pt").string());
  const auto a = at_best->backbone->named_parameters(), b = last->backbone->named_parameters();
  for (const auto& p : a) EXPECT_TRUE(torch::equal(p.value(), b[p.key()])) << p.key();
  const auto ma = at_best->mlpconv->named_parameters(), mb = last->mlpconv->named_parameters();
  for (const auto& p : ma) EXPECT_TRUE(torch::equal(p.value(), mb[p.key()])) << p.key();
}

TEST_F(TrainerTest, SeededTrainingOnOneThreadIsReproducible) {
  TrainRequest a = Request(2);
  a.stage = Stage::kCoarse;
  Train(a, [](const std::string&) {});
  const auto losses_a = Column(fs::path(a.out) / "coarse/log.csv", "val_loss");
  fs::rename(a.out, dir_ / "model_a");
  Train(a, [](const std::string&) {});
  EXPECT_EQ(Column(fs::path(a.out) / "coarse/log.csv", "val_loss"), losses_a);
  TrainRequest b = a;
  b.out = (dir_ / "model_b").string();
  b.options.seed = 2;
  Train(b, [](const std::string&) {});
  EXPECT_NE(Column(fs::path(b.out) / "coarse/log.csv", "val_loss"), losses_a);
}

TEST_F(TrainerTest, BadInputGivesClearErrors) {
  TrainRequest r = Request(1);
  r.train_data = {MakeDataset("empty", 0, 40, 3)};
  EXPECT_NE(ErrorOf(r).find("has no frames"), std::string::npos) << ErrorOf(r);
  r = Request(1);
  r.train_data = {MakeDataset("sparse", 5, 6, 4)};
  EXPECT_NE(ErrorOf(r).find("no frame has 10 detections in the image"), std::string::npos)
      << ErrorOf(r);
  r = Request(1);
  r.options.learning_rate = -0.1;
  EXPECT_EQ(ErrorOf(r), "train.learning_rate must be > 0, got -0.1");
  r = Request(1);
  r.options.loss_axis_weights = {1, 0, 4};
  EXPECT_EQ(ErrorOf(r), "train.loss_axis_weights must be > 0, got 0");
  r = Request(1);
  r.options.loss_axis_weights = {1, 4};
  EXPECT_EQ(ErrorOf(r), "train.loss_axis_weights must be [tilt, pan, roll], got 2 values");
  r = Request(1);
  r.options.device = Device::kCuda;
  EXPECT_NE(ErrorOf(r).find("--device cuda: CUDA is not available"), std::string::npos)
      << ErrorOf(r);

  const fs::path config = dir_ / "train.yaml";
  std::ofstream(config) << "epochs: 3\nsample:\n  widht_px: 64\n";
  try {
    LoadTrainOptions(config.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(config.string() + ":3: sample.widht_px: unknown key", 0),
              0u)
        << e.what();
  }
  std::ofstream(config, std::ios::trunc) << "epochs: 2\nloss: l1\n";
  try {
    LoadTrainOptions(config.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":2: loss: expected one of euclidean, geodesic; got"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(config, std::ios::trunc) << "learning_rate: -1\n";
  try {
    LoadTrainOptions(config.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), (config.string() + ":1: learning_rate must be > 0, got -1").c_str());
  }
}

// --set overrides the file (or the defaults) key by key, and its errors name the assignment.
TEST_F(TrainerTest, SetOverridesTheConfigKeyByKey) {
  const fs::path config = dir_ / "train.yaml";
  std::ofstream(config) << "epochs: 3\nlearning_rate: 0.001\nsample: {width_px: 64}\n";
  const TrainOptions o = LoadTrainOptions(
      config.string(), {"learning_rate=0.0004", "sample.roll_min_deg=-2", "loss=geodesic"});
  EXPECT_EQ(o.epochs, 3);
  EXPECT_EQ(o.learning_rate, 0.0004);
  EXPECT_EQ(o.sample.width_px, 64);
  EXPECT_EQ(o.sample.decalibration.roll_min_deg, -2);
  EXPECT_EQ(o.loss, LossFunction::kGeodesic);
  EXPECT_EQ(LoadTrainOptions("", {"batch_size=8"}).batch_size, 8);
  EXPECT_EQ(LoadTrainOptions("", {}).batch_size, TrainOptions{}.batch_size);
  auto error_of = [&](const std::string& assignment) -> std::string {
    try {
      LoadTrainOptions(config.string(), {assignment});
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error_of("epochs=0"), "--set epochs=0: epochs must be >= 1, got 0");
  EXPECT_EQ(error_of("learning_rate"), "--set learning_rate: expected key.path=value");
  EXPECT_EQ(error_of("sample.widht_px=3")
                .rfind("--set sample.widht_px=3: sample.widht_px: unknown key", 0),
            0u)
      << error_of("sample.widht_px=3");
}

// --init-from starts from another model's weights: with a vanishing learning rate the new
// model's first validation loss is the old model's best (up to batch norm's running statistics,
// which the epoch still updates), unlike a fresh model's.
TEST_F(TrainerTest, InitFromStartsFromAnotherModel) {
  TrainRequest a = Request(2);
  a.stage = Stage::kCoarse;
  a.options.dropout = 0;
  const auto first = Train(a, [](const std::string&) {});
  TrainRequest b = a;
  b.out = (dir_ / "finetuned").string();
  b.init_from = a.out;
  b.options.epochs = 1;
  b.options.learning_rate = 1e-12;
  const auto second = Train(b, [](const std::string&) {});
  EXPECT_NEAR(second[0].best_val_loss, first[0].best_val_loss, 0.005);
  TrainRequest fresh = b;
  fresh.out = (dir_ / "fresh").string();
  fresh.init_from.clear();
  const auto control = Train(fresh, [](const std::string&) {});
  EXPECT_GT(std::abs(control[0].best_val_loss - first[0].best_val_loss), 0.02);
  TrainRequest c = b;
  c.init_from = (dir_ / "no-such-model").string();
  EXPECT_NE(ErrorOf(c).find("--init-from: no model folder '" + c.init_from + "'"),
            std::string::npos)
      << ErrorOf(c);
  fs::create_directories(dir_ / "empty-model");
  c.init_from = (dir_ / "empty-model").string();
  EXPECT_NE(ErrorOf(c).find("no coarse.pt in that model folder"), std::string::npos) << ErrorOf(c);
}

// A long epoch says how far it has got: with progress_interval_s near 0 every batch but the last
// gives a line, its samples counting up to the epoch's; 0 gives none.
TEST_F(TrainerTest, ProgressLinesCountTheSamplesInsideAnEpoch) {
  TrainRequest r = Request(1);
  r.stage = Stage::kCoarse;
  r.options.progress_interval_s = 1e-9;
  const std::regex progress(
      R"(coarse epoch 1/1: (\d+) of (\d+) samples \((\d+) %\), train loss so far [0-9.]+, \d+ )"
      R"(samples/s, training ends in ~\d+ s)");
  std::vector<std::size_t> done;
  std::size_t total = 0;
  const std::vector<std::string> lines = TrainLines(r);
  for (const std::string& line : lines) {
    std::smatch m;
    if (!std::regex_match(line, m, progress)) continue;
    done.push_back(std::stoul(m[1]));
    total = std::stoul(m[2]);
  }
  const auto [mean, samples] = MeanDetections(lines);
  ASSERT_FALSE(samples.empty());
  const std::size_t training_samples = std::stoul(samples.substr(std::string("samples: ").size()));
  EXPECT_EQ(total, training_samples);
  // Batches of 4: one line after each batch but the last.
  ASSERT_EQ(done.size(), (training_samples + 3) / 4 - 1);
  for (std::size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i], 4 * (i + 1));

  r.options.progress_interval_s = 0;
  r.out = (dir_ / "quiet").string();
  const std::regex any_progress("samples \\(\\d+ %\\)");
  for (const std::string& line : TrainLines(r))
    EXPECT_FALSE(std::regex_search(line, any_progress)) << line;
  r.options.progress_interval_s = -1;
  EXPECT_EQ(ErrorOf(r), "train.progress_interval_s must be >= 0 (0: no progress lines), got -1");
}

// Caching the RGB features is a pass over every frame, minutes long on a real set: it logs
// progress lines as an epoch does, for the stage being frozen and for a fixed earlier stage.
TEST_F(TrainerTest, CachingTheRgbFeaturesPrintsProgressLines) {
  TrainRequest r = Request(2);
  r.train_data = {MakeDataset("train70", 70, 40, 1)};
  r.options.freeze_rgb_after_epochs = 1;
  r.options.progress_interval_s = 1e-9;
  const std::regex caching(R"((.+): caching (?:the|its) RGB stream's features: (\d+) of (\d+) )"
                           R"(frames \((\d+) %\), \d+ frames/s, done in ~\d+ s)");
  const std::regex cached(
      R"(coarse: RGB stream frozen after epoch 1; its features of (\d+) frames .*)");
  std::map<std::string, std::vector<std::size_t>> done;
  std::map<std::string, std::size_t> total;
  std::size_t cached_frames = 0;
  for (const std::string& line : TrainLines(r)) {
    std::smatch m;
    if (std::regex_match(line, m, cached)) cached_frames = std::stoul(m[1]);
    if (!std::regex_match(line, m, caching)) continue;
    done[m[1]].push_back(std::stoul(m[2]));
    total[m[1]] = std::stoul(m[3]);
  }
  // Batches of 32 over the 70 training frames, then the 6 validation frames after them: a line
  // after every batch but the last.
  ASSERT_EQ(cached_frames, 76u);
  EXPECT_EQ(total["coarse"], 76u);
  EXPECT_EQ(done["coarse"], (std::vector<std::size_t>{32, 64, 70}));
  // The fine stage's coarse net, fixed, caches the training frames' features for the redrawn
  // samples' residuals.
  EXPECT_EQ(total["coarse (fixed)"], 70u);
  EXPECT_EQ(done["coarse (fixed)"], (std::vector<std::size_t>{32, 64}));
  // The fine stage freezes its own stream too.
  EXPECT_EQ(done["fine"], (std::vector<std::size_t>{32, 64, 70}));

  r.options.progress_interval_s = 0;
  r.out = (dir_ / "quiet").string();
  for (const std::string& line : TrainLines(r))
    EXPECT_FALSE(std::regex_match(line, caching)) << line;
}

// A run killed in a frozen epoch keeps the RGB features it cached beside its checkpoints (its
// own stream's, and the coarse net's as the fine stage's fixed stage); resumed, it reads them back
// instead of computing them, trains as the uninterrupted run did, and removes them when it ends.
TEST_F(TrainerTest, AKilledRunResumesFromItsCachedFeatures) {
  TrainRequest whole = Request(3);
  whole.options.freeze_rgb_after_epochs = 1;
  const std::vector<std::string> whole_lines = TrainLines(whole);
  EXPECT_TRUE(HasLine(whole_lines, "removed the cached RGB features kept for a resumed run"));

  TrainRequest r = whole;
  r.out = (dir_ / "killed").string();
  const fs::path model(r.out);
  ASSERT_TRUE(TrainUntil(r, "coarse epoch 2/3: train loss"));
  EXPECT_TRUE(fs::exists(model / "coarse/rgb_features.bin"));
  r.resume = true;
  ASSERT_TRUE(TrainUntil(r, "fine epoch 2/3: train loss"));
  EXPECT_TRUE(fs::exists(model / "coarse/rgb_features_fixed.bin"));
  EXPECT_TRUE(fs::exists(model / "fine/rgb_features.bin"));
  const std::vector<std::string> lines = TrainLines(r);
  EXPECT_TRUE(HasLine(lines, "coarse (fixed): its features of 12 training frames"));
  EXPECT_TRUE(HasLine(lines, "read from " + (model / "coarse/rgb_features_fixed.bin").string()));
  EXPECT_TRUE(HasLine(lines, "fine: RGB stream frozen after epoch 1; its features of 18 frames"));
  EXPECT_TRUE(HasLine(lines, "read from " + (model / "fine/rgb_features.bin").string()));
  EXPECT_FALSE(HasLine(lines, "computing them again"));
  for (const char* stage : {"coarse", "fine"}) {
    for (const char* column : {"train_loss", "val_loss"}) {
      EXPECT_EQ(Column(model / stage / "log.csv", column),
                Column(fs::path(whole.out) / stage / "log.csv", column))
          << stage << " " << column;
    }
  }
  for (const char* stage : {"coarse.pt", "fine.pt"}) {
    CalibNet a(r.options.Network()), b(r.options.Network());
    LoadCheckpoint(a, (model / stage).string());
    LoadCheckpoint(b, (fs::path(whole.out) / stage).string());
    for (std::size_t i = 0; i < a->parameters().size(); ++i)
      EXPECT_TRUE(torch::equal(a->parameters()[i], b->parameters()[i])) << stage << " " << i;
  }
  for (const char* file :
       {"coarse/rgb_features.bin", "coarse/rgb_features_fixed.bin", "fine/rgb_features.bin"})
    EXPECT_FALSE(fs::exists(model / file)) << file;
}

// A cache that is cut short, or holds another key (other weights or frames), is computed again,
// and the run trains as the uninterrupted one.
TEST_F(TrainerTest, ABadFeatureCacheIsComputedAgain) {
  TrainRequest whole = Request(3);
  whole.stage = Stage::kCoarse;
  whole.options.freeze_rgb_after_epochs = 1;
  Train(whole, [](const std::string&) {});
  const auto cached = [&](const std::string& name,
                          const std::function<void(const fs::path&)>& spoil) {
    TrainRequest r = whole;
    r.out = (dir_ / name).string();
    const fs::path file = fs::path(r.out) / "coarse/rgb_features.bin";
    EXPECT_TRUE(TrainUntil(r, "coarse epoch 2/3: train loss"));
    spoil(file);
    r.resume = true;
    const std::vector<std::string> lines = TrainLines(r);
    EXPECT_EQ(Column(fs::path(r.out) / "coarse/log.csv", "train_loss"),
              Column(fs::path(whole.out) / "coarse/log.csv", "train_loss"));
    return lines;
  };
  const auto cut =
      cached("cut", [](const fs::path& f) { fs::resize_file(f, fs::file_size(f) / 2); });
  EXPECT_TRUE(HasLine(cut, "rgb_features.bin is cut short"));
  EXPECT_TRUE(HasLine(cut, ": computing them again"));
  const auto other = cached("other", [](const fs::path& f) {
    std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(8);  // the key, after the magic
    io.put('x');
  });
  EXPECT_TRUE(HasLine(other, "rgb_features.bin holds the features of other weights or frames"));
}

// radar_per_detection decides how a run started --init-from scales its radar input, whichever
// way the model it starts from did, and the log says when the two differ.
TEST_F(TrainerTest, InitFromFollowsRadarPerDetection) {
  TrainRequest summed = Request(1);
  summed.stage = Stage::kCoarse;
  Train(summed, [](const std::string&) {});
  const auto reference_of = [](const std::string& out) {
    Normalisation n;
    ConfigDocument::FromFile((fs::path(out) / "normalisation.yaml").string()).Read(&n);
    return n.radar_reference_detections;
  };
  ASSERT_EQ(reference_of(summed.out), 0);

  TrainRequest averaged = summed;
  averaged.out = (dir_ / "averaged").string();
  averaged.init_from = summed.out;
  averaged.options.radar_per_detection = true;
  const std::vector<std::string> lines = TrainLines(averaged);
  const auto [mean, samples] = MeanDetections(lines);
  ASSERT_FALSE(samples.empty());
  EXPECT_NEAR(reference_of(averaged.out), mean, 0.051) << samples;
  const auto said = [](const std::vector<std::string>& log, const std::string& what) {
    for (const std::string& line : log)
      if (line.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(said(lines,
                   "that model sums its radar input over the detections, this run "
                   "averages it"));

  TrainRequest summed_again = averaged;
  summed_again.out = (dir_ / "summed-again").string();
  summed_again.init_from = averaged.out;
  summed_again.options.radar_per_detection = false;
  EXPECT_TRUE(said(TrainLines(summed_again), "that model averages its radar input"));
  EXPECT_EQ(reference_of(summed_again.out), 0);

  TrainRequest same = averaged;
  same.out = (dir_ / "averaged-again").string();
  same.init_from = averaged.out;
  EXPECT_FALSE(said(TrainLines(same), "--init-from"));
  EXPECT_EQ(reference_of(same.out), reference_of(averaged.out));
}

TEST_F(TrainerTest, TrainedModelRunsTheCascadeOnAFrame) {
  TrainRequest r = Request(1);
  Train(r, [](const std::string&) {});
  const CascadeModel model = CascadeModel::Load(r.out, 1);
  EXPECT_TRUE(model.has_fine());
  EXPECT_EQ(model.sample().width_px, 64);
  const Dataset d = Dataset::Open(r.val_data.front());
  const FrameEntry& f = d.frames()[0];
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : d.ReadRadar(f)) points.push_back(p.position_m);
  const CameraModel camera = d.rig(0).camera.Model();
  const Eigen::Isometry3d H(d.rig(0).T_camera_radar);
  const auto e = model.Run(d.ReadImage(f), camera, H, points);
  // The estimate is the cascade formula of docs/method.md with the two predicted corrections.
  EXPECT_TRUE(test::MatricesNear(e.H_fine.matrix(),
                                 CascadeEstimate(e.q_coarse, e.q_fine, H).matrix(), 1e-12));
  EXPECT_NEAR(e.q_coarse.norm(), 1.0, 1e-12);
  // Deterministic inference.
  const auto again = model.Run(d.ReadImage(f), camera, H, points);
  EXPECT_EQ(again.q_fine.coeffs(), e.q_fine.coeffs());
  EXPECT_THROW(CascadeModel::Load((dir_ / "nothing").string()), Error);
}

// Raising fine_stages on a trained model and resuming trains the new stage alone, on the
// residuals of the two before it; the loaded cascade then applies the third net to the radar
// image re-projected with the two-stage estimate.
TEST_F(TrainerTest, AFineStageAddedOnResumeTrainsAloneAndRunsLast) {
  TrainRequest r = Request(2);
  const auto first = Train(r, [](const std::string&) {});
  const fs::path model(r.out);
  const std::string coarse_log = ReadWholeFile((model / "coarse/log.csv").string());
  const std::string fine_log = ReadWholeFile((model / "fine/log.csv").string());
  const auto [image, camera, points, H] = DecalibratedFirstFrame(r.val_data.front(), {3, -4, 2});
  const auto two = CascadeModel::Load(r.out, 1).Run(image, camera, H, points);

  r.resume = true;
  r.options.fine_stages = 2;
  const auto summaries = Train(r, [](const std::string&) {});
  ASSERT_EQ(summaries.size(), 3u);
  EXPECT_EQ(summaries[2].stage, "fine2");
  // The stages trained before report their best error from their logs (4 decimals there).
  EXPECT_NEAR(summaries[0].best_val_total_deg, first[0].best_val_total_deg, 1e-4);
  EXPECT_NEAR(summaries[1].best_val_total_deg, first[1].best_val_total_deg, 1e-4);
  EXPECT_EQ(ReadWholeFile((model / "coarse/log.csv").string()), coarse_log);
  EXPECT_EQ(ReadWholeFile((model / "fine/log.csv").string()), fine_log);
  EXPECT_EQ(Column(model / "fine2/log.csv", "epoch"), (std::vector<std::string>{"1", "2"}));
  const CascadeModel three_stages = CascadeModel::Load(r.out, 1);
  EXPECT_EQ(three_stages.fine_stages(), 2);
  const auto three = three_stages.Run(image, camera, H, points);
  EXPECT_EQ(three.q_coarse.coeffs(), two.q_coarse.coeffs());
  EXPECT_TRUE(test::MatricesNear(three.H_fine.matrix(),
                                 CascadeEstimate(three.q_coarse, three.q_fine, H).matrix(), 1e-12));

  // fine2 on its own, as the coarse net of a one-net folder, fed the two-stage estimate.
  const fs::path alone = dir_ / "fine2-alone";
  fs::create_directories(alone);
  for (const char* file : {"train.yaml", "normalisation.yaml"})
    fs::copy_file(model / file, alone / file);
  fs::copy_file(model / "fine2.pt", alone / "coarse.pt");
  const auto third = CascadeModel::Load(alone.string(), 1).Run(image, camera, two.H_fine, points);
  // Far enough from the identity that a cascade skipping fine2 would fail the next check.
  EXPECT_GT(third.q_coarse.angularDistance(Eigen::Quaterniond::Identity()), 0.01);
  EXPECT_TRUE(test::MatricesNear(three.H_fine.matrix(),
                                 ApplyCorrection(third.q_coarse, two.H_fine).matrix(), 1e-5));

  // A folder whose train.yaml promises more stages than it holds is refused.
  fs::remove(model / "fine2.pt");
  try {
    CascadeModel::Load(r.out, 1);
    ADD_FAILURE() << "a model without its fine2.pt loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no fine2.pt"), std::string::npos) << e.what();
  }
  TrainRequest bad = r;
  bad.out = (dir_ / "bad").string();
  bad.options.fine_stages = 4;
  EXPECT_NE(ErrorOf(bad).find("train.fine_stages must be in [1, 3], got 4"), std::string::npos)
      << ErrorOf(bad);
}

// A model folder runs the same cascade on the reference paths, the fast fp32 paths (the
// default) and bf16: fp32 within float rounding, bf16 within a tenth of a degree.
TEST_F(TrainerTest, SavedModelPredictsTheSameOnEveryComputePath) {
  TrainRequest r = Request(1);

  Train(r, [](const std::string&) {});
  const auto [image, camera, points, H] = DecalibratedFirstFrame(r.val_data.front(), {4, -3, 2});
  const auto reference = CascadeModel::Load(r.out, 1, ComputeOptions{false, Precision::kFloat32})
                             .Run(image, camera, H, points);
  const auto fast = CascadeModel::Load(r.out, 1).Run(image, camera, H, points);
  const auto bf16 = CascadeModel::Load(r.out, 1, ComputeOptions{true, Precision::kBFloat16})
                        .Run(image, camera, H, points);
  EXPECT_TRUE(test::RotationsNear(reference.q_coarse, fast.q_coarse, 1e-5));
  EXPECT_TRUE(test::RotationsNear(reference.q_fine, fast.q_fine, 1e-5));
  EXPECT_TRUE(test::RotationsNear(reference.q_fine, bf16.q_fine, 0.1 * M_PI / 180));
  // Not all the same rotation: the nets predict something, which the paths then agree on.
  EXPECT_GT(reference.q_coarse.angularDistance(Eigen::Quaterniond::Identity()), 1e-4);
}

TEST_F(TrainerTest, BatchedInferenceMatchesOneFrameAtATime) {
  TrainRequest r = Request(1);
  Train(r, [](const std::string&) {});
  const CascadeModel model = CascadeModel::Load(r.out, 1);
  const Dataset d = Dataset::Open(r.val_data.front());
  const CameraModel camera = d.rig(0).camera.Model();
  std::vector<cv::Mat> images;
  std::vector<std::vector<Eigen::Vector3d>> points;
  for (const FrameEntry& f : d.frames()) {
    images.push_back(d.ReadImage(f));
    points.emplace_back();
    for (const auto& p : d.ReadRadar(f)) points.back().push_back(p.position_m);
  }
  std::vector<CascadeModel::Input> inputs;
  Rng rng(5);
  for (std::size_t i = 0; i < images.size(); ++i) {
    Decalibration dec;
    dec.angles = {rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-3, 3)};
    inputs.push_back({&images[i], &camera,
                      Decalibrate(dec, Eigen::Isometry3d(d.rig(0).T_camera_radar)), &points[i]});
  }
  // Batches of 4 over 6 frames: one full batch and a partial one.
  const auto batched = model.RunBatch(inputs, 4);
  ASSERT_EQ(batched.size(), inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto one = model.Run(images[i], camera, inputs[i].H_init, points[i]);
    EXPECT_LT((one.q_coarse.coeffs() - batched[i].q_coarse.coeffs()).norm(), 1e-5) << i;
    EXPECT_TRUE(test::MatricesNear(one.H_fine.matrix(), batched[i].H_fine.matrix(), 1e-5)) << i;
  }
  // Different inputs give different estimates (the batch is not one sample repeated).
  EXPECT_GT((batched[0].q_coarse.coeffs() - batched[1].q_coarse.coeffs()).norm(), 1e-7);
}

// With restart pairs the estimate is the rotation average of the first pass and of passes started
// from rotations of its result drawn from the trained range and from their inverses, with the
// input's seed; the same seed gives the same estimate, another seed another; starts that fail
// the filter are not run.
TEST_F(TrainerTest, RestartPairsAverageTheCascadeFromAroundItsFirstEstimate) {
  // No filter, so that every restart runs whatever a tiny model's first estimate (tens of
  // degrees off) does to the detections; the filter is the model folder's, changed below.
  TrainRequest r = Request(1);
  r.options.sample.min_projected = 0;
  Train(r, [](const std::string&) {});
  CascadeModel model = CascadeModel::Load(r.out, 1);
  const auto [image, camera, points, H] = DecalibratedFirstFrame(r.val_data.front(), {4, -3, 2});
  const CascadeModel::Input input{&image, &camera, H, &points, 7};
  const CascadeModel::Estimate first = model.RunBatch({input}).front();

  // The passes the restarts must run, drawn as the model documents.
  DecalibrationOptions range = model.sample().decalibration;
  range.translation_m = 0;
  DecalibrationSampler sampler(range, DeriveSeed(7, Stream::kRestarts, 0));
  auto correction = [&](const Eigen::Isometry3d& estimate) {
    return Eigen::Quaterniond(estimate.linear() * H.linear().transpose());
  };
  std::vector<Eigen::Quaterniond> coarse{correction(first.H_coarse)};
  std::vector<Eigen::Quaterniond> fine{correction(first.H_fine)};
  for (int k = 0; k < 2; ++k) {
    const Eigen::Isometry3d turn = sampler.Sample().Transform();
    for (const Eigen::Isometry3d& start : {turn * first.H_fine, turn.inverse() * first.H_fine}) {
      const auto pass = model.Run(image, camera, start, points);
      coarse.push_back(correction(pass.H_coarse));
      fine.push_back(correction(pass.H_fine));
    }
  }
  model.set_restart_pairs(2);
  const CascadeModel::Estimate restarted = model.RunBatch({input}).front();
  EXPECT_TRUE(test::MatricesNear(restarted.H_coarse.matrix(),
                                 ApplyCorrection(AverageRotations(coarse), H).matrix(), 1e-5));
  EXPECT_TRUE(test::MatricesNear(restarted.H_fine.matrix(),
                                 ApplyCorrection(AverageRotations(fine), H).matrix(), 1e-5));
  EXPECT_TRUE(test::MatricesNear(restarted.H_fine.matrix(),
                                 CascadeEstimate(restarted.q_coarse, restarted.q_fine, H).matrix(),
                                 1e-9));
  // The restarts moved the estimate, deterministically per seed.
  EXPECT_FALSE(test::MatricesNear(restarted.H_fine.matrix(), first.H_fine.matrix(), 1e-9));
  EXPECT_TRUE(test::MatricesNear(model.RunBatch({input}).front().H_fine.matrix(),
                                 restarted.H_fine.matrix(), 1e-12));
  CascadeModel::Input other = input;
  other.seed = 8;
  EXPECT_FALSE(test::MatricesNear(model.RunBatch({other}).front().H_fine.matrix(),
                                  restarted.H_fine.matrix(), 1e-9));
  EXPECT_THROW(model.set_restart_pairs(-1), Error);

  // The same model with a filter no start can pass (more detections than the frame has): no
  // restart runs and the estimate is the first pass's.
  const fs::path filtered = dir_ / "filtered";
  fs::create_directories(filtered);
  for (const char* f : {"coarse.pt", "fine.pt", "normalisation.yaml"})
    fs::copy_file(fs::path(r.out) / f, filtered / f);
  std::string yaml = ReadWholeFile((fs::path(r.out) / "train.yaml").string());
  const std::size_t at = yaml.find("min_projected: 0");
  ASSERT_NE(at, std::string::npos) << yaml;
  yaml.replace(at, std::string("min_projected: 0").size(),
               "min_projected: " + std::to_string(points.size() + 1));
  WriteFileAtomically((filtered / "train.yaml").string(), yaml);
  CascadeModel strict = CascadeModel::Load(filtered.string(), 1);
  strict.set_restart_pairs(2);
  EXPECT_TRUE(test::MatricesNear(strict.RunBatch({input}).front().H_fine.matrix(),
                                 first.H_fine.matrix(), 1e-9));
}

TEST_F(TrainerTest, BudgetEndsAStageBeforeAnEpochWouldOverrun) {
  TrainRequest r = Request(50);
  r.options.stage_budget_minutes = 1e-4;  // 6 ms: only the first epoch fits
  const auto summaries = Train(r, [](const std::string&) {});
  ASSERT_EQ(summaries.size(), 2u);
  for (const auto& s : summaries) {
    EXPECT_EQ(s.epochs_run, 1) << s.stage;
    EXPECT_EQ(s.stop_reason, StopReason::kBudget) << s.stage;
  }
  r = Request(2);
  r.out = (dir_ / "model-2").string();
  for (const auto& s : Train(r, [](const std::string&) {}))
    EXPECT_EQ(s.stop_reason, StopReason::kEpochs);
  r.options.stage_budget_minutes = -1;
  EXPECT_NE(ErrorOf(r).find("train.stage_budget_minutes must be >= 0"), std::string::npos);
}

TEST_F(TrainerTest, CorruptCheckpointIsRefused) {
  TrainRequest r = Request(1);
  r.stage = Stage::kCoarse;
  Train(r, [](const std::string&) {});
  const fs::path last = fs::path(r.out) / "coarse/last.pt";
  const auto size = fs::file_size(last);
  fs::resize_file(last, size / 2);  // truncated, as by a full disk
  r.options.epochs = 2;
  r.resume = true;
  EXPECT_NE(ErrorOf(r).find("coarse/last.pt: corrupt or not a radcam checkpoint"),
            std::string::npos)
      << ErrorOf(r);
}

}  // namespace
}  // namespace radcam::train
