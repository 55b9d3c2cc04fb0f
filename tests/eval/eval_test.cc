#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/csv.h"
#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/core/rotation.h"
#include "radcam/eval/compare.h"
#include "radcam/eval/evaluate.h"
#include "radcam/eval/score.h"
#include "radcam/refine/motion_pan.h"
#include "radcam/scenarios/scenario.h"
#include "radcam/synth/generate.h"
#include "radcam/train/model.h"
#include "radcam/train/model_card.h"
#include "radcam/train/trainer.h"

namespace radcam::eval {
namespace {

namespace fs = std::filesystem;

RotationError E(double t, double p, double r, double total) { return {t, p, r, total}; }

GTEST_TEST(Metrics, SummaryOfConstructedErrors) {
  const Summary s =
      Summarise({E(1, 2, 3, 4), E(3, 2, 1, 4), E(2, 8, 2, 10), E(2, 0, 2, 2), E(7, 3, 2, 5)});
  EXPECT_EQ(s.count, 5);
  EXPECT_DOUBLE_EQ(s.mean.tilt_deg, 3.0);
  EXPECT_DOUBLE_EQ(s.mean.pan_deg, 3.0);
  EXPECT_DOUBLE_EQ(s.mean.total_deg, 5.0);
  EXPECT_DOUBLE_EQ(s.median.tilt_deg, 2.0);
  EXPECT_DOUBLE_EQ(s.median.total_deg, 4.0);
  // p95 of pan {0, 2, 2, 3, 8}: position 0.95 * 4 = 3.8, so 3 + 0.8 * (8 - 3).
  EXPECT_NEAR(s.p95.pan_deg, 7.0, 1e-12);
  // Known tilt / pan / roll errors give exactly those numbers.
  const Eigen::Matrix3d truth = RotationFromTiltPanRoll({-80, 1, 0});
  const RotationError e =
      RotationErrorDeg(RotationFromTiltPanRoll({0.5, -0.25, 1.5}) * truth, truth);
  EXPECT_NEAR(e.tilt_deg, 0.5, 1e-12);
  EXPECT_NEAR(e.pan_deg, 0.25, 1e-12);
  EXPECT_NEAR(e.roll_deg, 1.5, 1e-12);
}

// Noisy per-frame corrections around a true one converge to it as the window grows.
GTEST_TEST(Temporal, AveragingConvergesWithTheWindow) {
  const Eigen::Quaterniond truth(RotationFromTiltPanRoll({4, -3, 2}));
  Rng rng(5);
  std::vector<Eigen::Quaterniond> frames;
  for (int i = 0; i < 2000; ++i) {
    frames.push_back(truth * Eigen::Quaterniond(RotationFromTiltPanRoll(
                                 {rng.Normal(0, 1), rng.Normal(0, 1), rng.Normal(0, 2)})));
  }
  double previous = 1e9;
  for (int w : {1, 4, 16, 64}) {
    double sum = 0;
    int n = 0;
    for (std::size_t s = 0; s + w <= frames.size(); s += w, ++n) {
      const std::vector<Eigen::Quaterniond> window(frames.begin() + s, frames.begin() + s + w);
      sum += TotalAngleDeg(AverageRotations(window) * truth.conjugate());
    }
    const double mean = sum / n;
    EXPECT_LT(mean, previous * 0.6) << "window " << w;  // ~1/sqrt(4) per step
    previous = mean;
  }
  EXPECT_LT(previous, 0.5);
}

// Each frame's correction run here through the model one frame at a time, from the extrinsic
// `current_of(frame)`: R_fine R_current^T, what calibrate averages.
std::vector<Eigen::Matrix3d> PerFrameCorrections(
    const std::string& model, const Dataset& d,
    const std::function<Eigen::Isometry3d(const FrameEntry&)>& current_of) {
  const train::CascadeModel cascade = train::CascadeModel::Load(model, 1);
  std::vector<Eigen::Matrix3d> out;
  for (const FrameEntry& e : d.frames()) {
    const CameraModel camera = d.rig(e.rig_id).camera.Model();
    const Eigen::Isometry3d current = current_of(e);
    const cv::Mat image = d.ReadImage(e);
    std::vector<Eigen::Vector3d> points;
    for (const RadarRecord& r : d.ReadRadar(e)) points.push_back(r.position_m);
    const auto est = cascade.RunBatch({{&image, &camera, current, &points, 0}});
    out.push_back(est[0].H_fine.linear() * current.linear().transpose());
  }
  return out;
}

// The chordal mean: the rotation nearest to the sum of the matrices (by SVD), computed here
// independently of radcam's quaternion averaging.
Eigen::Matrix3d ChordalMean(const std::vector<Eigen::Matrix3d>& rotations) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& R : rotations) sum += R;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) flip(2, 2) = -1;
  return svd.matrixU() * flip * svd.matrixV().transpose();
}

class EvalTest : public test::TempDirTest {
 protected:
  std::string MakeDataset(const std::string& name, int frames, std::uint64_t seed) {
    return test::MakeTinyDataset(dir_ / name, frames, 40, seed);
  }
  std::string TinyModel(const DecalibrationOptions& decalibration = {}, int fine_stages = 1,
                        int min_projected = train::SampleOptions().min_projected) {
    train::TrainRequest r;
    r.options.sample.decalibration = decalibration;
    r.options.fine_stages = fine_stages;
    r.train_data = {MakeDataset("train", 8, 1)};
    r.val_data = {MakeDataset("val", 4, 2)};
    r.out = (dir_ / "model").string();
    r.options.sample.min_projected = min_projected;
    r.options.epochs = 1;
    r.options.batch_size = 4;
    r.options.threads = 1;
    r.options.sample.width_px = 64;
    r.options.sample.height_px = 40;
    train::Train(r, [](const std::string&) {});
    return r.out;
  }
};

// With two fine stages the fine row is the cascade after both, and the report says so.
TEST_F(EvalTest, ReportNamesTheFineStagesOfTheModel) {
  const std::string model = TinyModel({}, 2);
  EvalOptions o;
  o.threads = 1;
  const Report r = Evaluate({MakeDataset("test", 4, 3)}, model, o, [](const std::string&) {});
  EXPECT_EQ(r.fine_stages, 2);
  WriteReport(r, (dir_ / "report").string());
  std::ifstream in(dir_ / "report/report.json");
  EXPECT_EQ(nlohmann::json::parse(in)["fine_stages"], 2);
  EXPECT_NE(ReadWholeFile((dir_ / "report/report.md").string())
                .find("the fine row is after the cascade's 2 fine stages (fine and fine2)"),
            std::string::npos);
}

TEST_F(EvalTest, RandomProtocolWritesTheWholeReport) {
  const std::string model = TinyModel();
  const std::string test = MakeDataset("test", 6, 3);
  EvalOptions o;
  o.threads = 1;
  const Report r = Evaluate({test}, model, o, [](const std::string&) {});
  EXPECT_EQ(r.frames, 6);
  EXPECT_EQ(r.samples, 6);
  EXPECT_EQ(r.errors[EvalStage::kFine].size(), 6u);
  const fs::path out = dir_ / "report";
  WriteReport(r, out.string());
  for (const char* f : {"report.json", "report.md", "histograms.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["protocol"], "random");
  EXPECT_EQ(j["samples"], 6);
  EXPECT_EQ(j["fine_stages"], 1);  // the model of TinyModel: the paper's two stages
  for (const char* stage : {"initial", "coarse", "fine"}) {
    for (const char* axis : {"tilt", "pan", "roll", "total"}) {
      EXPECT_TRUE(j["stages"][stage][axis].is_number()) << stage << "." << axis;
      EXPECT_TRUE(j["medians"][stage][axis].is_number());
      EXPECT_TRUE(j["p95"][stage][axis].is_number());
    }
  }
  // The initial error is the sampled decalibration's: a few degrees, as drawn.
  EXPECT_GT(j["stages"]["initial"]["total"].get<double>(), 1.0);
  EXPECT_LT(j["stages"]["initial"]["total"].get<double>(), 15.0);

  // samples.csv: one row per sample whose signed errors give back the report's mean absolute
  // errors and biases.
  const CsvTable csv = CsvTable::Read((out / "samples.csv").string());
  ASSERT_EQ(csv.rows(), 6u);
  double abs_tilt = 0, signed_pan = 0, total = 0;
  for (std::size_t i = 0; i < csv.rows(); ++i) {
    EXPECT_EQ(csv.Text(i, csv.Column("frame")), r.sample_frames[i]);
    abs_tilt += std::abs(csv.Number(i, csv.Column("fine_tilt_deg"))) / 6;
    signed_pan += csv.Number(i, csv.Column("fine_pan_deg")) / 6;
    total += csv.Number(i, csv.Column("fine_total_deg")) / 6;
    const double trusted = csv.Number(i, csv.Column("trusted"));
    EXPECT_TRUE(trusted == 0 || trusted == 1);
  }
  EXPECT_NEAR(abs_tilt, j["stages"]["fine"]["tilt"].get<double>(), 1e-3);
  EXPECT_NEAR(signed_pan, j["bias"]["fine"]["pan"].get<double>(), 1e-3);
  EXPECT_NEAR(total, j["stages"]["fine"]["total"].get<double>(), 1e-3);
  // The initial error leaves all of itself.
  for (const char* axis : {"tilt", "pan", "roll"})
    EXPECT_NEAR(j["residual_slope"]["initial"][axis].get<double>(), 1.0, 1e-9) << axis;
  EXPECT_TRUE(j["residual_slope"]["fine"]["roll"].is_number());
}

// Restarts change the estimates, not the samples: the same decalibrations and initial errors,
// other coarse and fine errors, and the report says how many pairs of restarts each sample had.
TEST_F(EvalTest, RestartsKeepTheSamplesAndAreReported) {
  // No filter, so that every restart runs whatever a tiny model's estimates (tens of degrees
  // off) do to the detections (the filter's part is TrainerTest's).
  const std::string model = TinyModel({}, 1, 0);
  const std::string test = MakeDataset("test", 6, 3);
  EvalOptions o;
  o.threads = 1;
  const Report single = Evaluate({test}, model, o, [](const std::string&) {});
  o.restart_pairs = 2;
  const Report restarted = Evaluate({test}, model, o, [](const std::string&) {});
  EXPECT_EQ(single.restart_pairs, 0);
  EXPECT_EQ(restarted.restart_pairs, 2);
  ASSERT_EQ(restarted.samples, single.samples);
  EXPECT_EQ(restarted.sample_frames, single.sample_frames);
  EXPECT_EQ(restarted.stages[EvalStage::kInitial].mean.total_deg,
            single.stages[EvalStage::kInitial].mean.total_deg);
  EXPECT_NE(restarted.stages[EvalStage::kFine].mean.total_deg,
            single.stages[EvalStage::kFine].mean.total_deg);
  const fs::path out = dir_ / "report";
  WriteReport(restarted, out.string());
  std::ifstream in(out / "report.json");
  EXPECT_EQ(nlohmann::json::parse(in)["restart_pairs"], 2);
  EXPECT_NE(ReadWholeFile((out / "report.md").string()).find("from 2 opposite pairs of restarts"),
            std::string::npos);

  o.protocol = Protocol::kStatic;
  o.decalibrations = 2;
  const Report static_restarted = Evaluate({test}, model, o, [](const std::string&) {});
  o.restart_pairs = 0;
  const Report static_single = Evaluate({test}, model, o, [](const std::string&) {});
  EXPECT_EQ(static_restarted.samples, static_single.samples);
  EXPECT_NE(static_restarted.stages[EvalStage::kFine].mean.total_deg,
            static_single.stages[EvalStage::kFine].mean.total_deg);
}

// The refinement adds a stage and leaves the cascade's alone; every output names it. (What it
// does to the error is refine/'s test and bench/refine's figures.)
TEST_F(EvalTest, RefinementAddsAStageBesideTheCascade) {
  const std::string model = TinyModel({}, 1, 0);
  const std::string test = test::MakeTinyDataset(dir_ / "fixed", 6, 40, 3, 0, true);
  EvalOptions o;
  o.threads = 1;
  const Report plain = Evaluate({test}, model, o, [](const std::string&) {});
  o.refine = true;
  o.refine_options.background_frames = 5;
  const Report refined = Evaluate({test}, model, o, [](const std::string&) {});
  EXPECT_EQ(plain.stages[EvalStage::kRefined].count, 0);
  ASSERT_EQ(refined.stages[EvalStage::kRefined].count, refined.samples);
  for (EvalStage stage : {EvalStage::kInitial, EvalStage::kCoarse, EvalStage::kFine}) {
    EXPECT_EQ(refined.stages[stage].mean.total_deg, plain.stages[stage].mean.total_deg);
  }
  // A tiny model's estimates put the detections far off the image: the refinement, finding
  // nothing in reach, leaves them where they were rather than chase noise.
  EXPECT_NEAR(refined.stages[EvalStage::kRefined].mean.total_deg,
              refined.stages[EvalStage::kFine].mean.total_deg, 1.0);

  const fs::path out = dir_ / "refined";
  WriteReport(refined, out.string());
  std::ifstream in(out / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["counts"]["refined"], refined.samples);
  EXPECT_EQ(j["refine"]["background_frames"], 5);
  EXPECT_EQ(j["refine"]["foreground_threshold"], refine::RefineOptions().foreground_threshold);
  EXPECT_EQ(j["refine"]["roll_starts"], refine::RefineOptions().roll_starts);
  EXPECT_NE(ReadWholeFile((out / "report.md").string()).find("| refined |"), std::string::npos);
  const std::string csv = ReadWholeFile((out / "samples.csv").string());
  EXPECT_NE(csv.find(",trusted,refined_tilt_deg,refined_pan_deg,refined_roll_deg,refined_rms_px,"
                     "refine_initial_rms_px\n"),
            std::string::npos);
  ASSERT_EQ(refined.sample_refine_rms_px.size(), static_cast<std::size_t>(refined.samples));
  ASSERT_EQ(refined.sample_refine_initial_rms_px.size(), static_cast<std::size_t>(refined.samples));
  // No lower edge in a view where nothing moves: every detection counts as truncated.
  EXPECT_NEAR(refined.sample_refine_rms_px.front(), refined.refine_options.truncation_px, 1e-9);
  EXPECT_NEAR(refined.sample_refine_initial_rms_px.front(), refined.refine_options.truncation_px,
              1e-9);
  const fs::path plain_out = dir_ / "plain";
  WriteReport(plain, plain_out.string());
  // The table over reports gets a refined column, "—" where a report has none.
  const std::string table =
      CompareReports({{"with", out.string()}, {"without", plain_out.string()}}, CompareOptions{});
  EXPECT_NE(table.find("| fine / initial | flagged | refined |"), std::string::npos) << table;
  EXPECT_NE(table.find(" % | " + std::to_string(refined.untrusted_samples) + " | "),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("% | " + std::to_string(plain.untrusted_samples) + " | — |"),
            std::string::npos)
      << table;
  EXPECT_EQ(ReadWholeFile((plain_out / "samples.csv").string()).find("refined"), std::string::npos);

  o.protocol = Protocol::kStatic;
  o.decalibrations = 2;
  const Report static_refined = Evaluate({test}, model, o, [](const std::string&) {});
  EXPECT_EQ(static_refined.stages[EvalStage::kRefined].count, 2);  // one per decalibration

  // Frames that are not their median background: no fixed camera, no refinement.
  const std::string moving = MakeDataset("moving", 6, 3);
  try {
    Evaluate({moving}, model, o, [](const std::string&) {});
    ADD_FAILURE() << "a camera that moves was refined";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(moving + ", rig 0: its frames differ"), std::string::npos)
        << e.what();
  }
  o.refine_options.truncation_px = -1;
  try {
    Evaluate({test}, model, o, [](const std::string&) {});
    ADD_FAILURE() << "invalid refine options were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("refine.truncation_px"), std::string::npos) << e.what();
  }
}

// A test set of several stations gets a row per station, and the drawn values their bias
// follows: Pearson's r recomputed here from stations.csv, numbers only, constants left out.
// A rig that moves has no station background: --refine stops with the reason before any number
// is computed, in eval and in calibrate; without --refine the same data evaluates.
TEST_F(EvalTest, RefinementRefusesARigThatMoves) {
  const std::string model = TinyModel({}, 1, 0);
  const std::string moving = test::MakeTinyDataset(dir_ / "moving", 6, 40, 3, 0, true, true);
  EvalOptions o;
  o.threads = 1;
  EXPECT_GT(Evaluate({moving}, model, o, [](const std::string&) {}).samples, 0);
  o.refine = true;
  for (int calibrate = 0; calibrate < 2; ++calibrate) {
    try {
      if (calibrate) {
        CalibrateOptions c;
        c.threads = 1;
        c.refine = true;
        Calibrate({moving}, model, c, [](const std::string&) {});
      } else {
        Evaluate({moving}, model, o, [](const std::string&) {});
      }
      ADD_FAILURE() << "--refine ran on a moving rig (calibrate " << calibrate << ")";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(moving + ": --refine needs a fixed station"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("moving_rig: true"), std::string::npos) << e.what();
    }
  }
}

// A real station: 40 frames of a9-gantry (SUMO, OSMesa, the radar model) at 240x150, generated
// once for the refinement tests below.
// `height_m`: where its radar reflects above the road (radcam's default 0.5).
std::string RealStation(const fs::path& dir, double height_m = 0.5) {
  const fs::path out = dir / (height_m == 0.5 ? std::string("a9-station")
                                              : "a9-station-h" + std::to_string(height_m));
  if (!fs::exists(out / "frames.csv")) {
    ScenarioFile file = ScenarioFile::Open("a9-gantry");
    for (const char* set : {"sampling.seed=9", "sampling.frames_per_episode=40",
                            "sampling.image_width_px=240", "sampling.image_height_px=150"}) {
      file.Set(set);
    }
    file.Set("station.radar.model.reflection_height_m=" + std::to_string(height_m));
    synth::Generate(file, out.string(), {}, {});
  }
  return out.string();
}

// A station model saw no flat frame in training (its normalisation's flat_radar_share 0): a 2D
// radar that stores z = 0 (nuScenes' storage) must reach it on the plane its reflections lie in,
// as the same radar reporting that plane's points does. The same station and seed, one radar
// flat and one not: the same samples, the same estimates, per frame and over the station. A copy
// of the model that says it was trained on flat frames gets them as stored, and is far off.
TEST_F(EvalTest, AStationModelReadsA2DRadarsFlatDetectionsOnTheirPlane) {
  auto station = [&](bool flat) {
    const fs::path out = dir_ / (flat ? "flat" : "plane");
    ScenarioFile file = ScenarioFile::Open("a9-gantry");
    for (const char* set : {"sampling.seed=9", "sampling.frames_per_episode=12",
                            "sampling.image_width_px=240", "sampling.image_height_px=150"}) {
      file.Set(set);
    }
    file.Set(std::string("station.radar.model.zero_z=") + (flat ? "true" : "false"));
    synth::Generate(file, out.string(), {}, {});
    return out.string();
  };
  const std::string plane = station(false), flat = station(true);
  {
    const Dataset d = Dataset::Open(flat);
    for (const FrameEntry& e : d.frames()) {
      for (const RadarRecord& r : d.ReadRadar(e)) ASSERT_EQ(r.position_m.z(), 0) << e.id;
    }
  }
  EvalOptions o;
  o.threads = 2;
  o.seed = 2;
  auto quiet = [](const std::string&) {};
  const Report a = Evaluate({plane}, "a9-gantry", o, quiet),
               b = Evaluate({flat}, "a9-gantry", o, quiet);
  ASSERT_EQ(a.samples, b.samples);
  for (EvalStage stage : {EvalStage::kInitial, EvalStage::kCoarse, EvalStage::kFine}) {
    EXPECT_NEAR(a.stages[stage].mean.total_deg, b.stages[stage].mean.total_deg, 0.01);
  }
  CalibrateOptions co;
  co.threads = 2;
  const TiltPanRoll dec{3.0, -4.0, 2.0};
  co.drive_decalibration = &dec;
  const Calibration ca = Calibrate({plane}, "a9-gantry", co, quiet),
                    cb = Calibrate({flat}, "a9-gantry", co, quiet);
  EXPECT_EQ(ca.frames_used, cb.frames_used);
  EXPECT_NEAR(ca.corrected_error.total_deg, cb.corrected_error.total_deg, 0.01);

  const fs::path told = dir_ / "told-flat";
  fs::copy(train::ResolveModel("a9-gantry"), told);
  std::string norm = ReadWholeFile((told / "normalisation.yaml").string());
  const std::size_t at = norm.find("flat_radar_share: 0");
  ASSERT_NE(at, std::string::npos) << norm;
  norm.replace(at, std::string("flat_radar_share: 0").size(), "flat_radar_share: 1");
  std::ofstream((told / "normalisation.yaml").string()) << norm;
  const Report c = Evaluate({flat}, told.string(), o, quiet);
  EXPECT_GT(c.stages[EvalStage::kFine].mean.total_deg,
            b.stages[EvalStage::kFine].mean.total_deg + 1.0);
  std::cout << "fine on the plane " << a.stages[EvalStage::kFine].mean.total_deg << ", flat "
            << b.stages[EvalStage::kFine].mean.total_deg << ", flat as stored "
            << c.stages[EvalStage::kFine].mean.total_deg << " deg; calibrate "
            << ca.corrected_error.total_deg << " / " << cb.corrected_error.total_deg << "\n";
}

// Decalibrations within +-deg on every axis and no translation noise: starts within the
// refinement's reach.
DecalibrationOptions RotationsWithin(double deg) {
  DecalibrationOptions d;
  d.tilt_min_deg = d.pan_min_deg = d.roll_min_deg = -deg;
  d.tilt_max_deg = d.pan_max_deg = d.roll_max_deg = deg;
  d.translation_m = 0;
  return d;
}

// A radar that reflects elsewhere than radcam's 0.5 m: lowered by 0.5 m, its detections land
// below or above the lower edges and the per-frame refinement turns the tilt to make up for it.
// With the height estimated (refine_options.estimate_road_offset), one height for the station's
// frames, each still refined alone, must be found near the radar's and the tilt error must
// shrink.
TEST_F(EvalTest, RefinementFindsTheStationsReflectionHeight) {
  const std::string model = TinyModel(RotationsWithin(0.8));
  for (double height_m : {0.1, 1.1}) {
    const std::string station = RealStation(dir_, height_m);
    EvalOptions o;
    o.threads = 2;
    o.seed = 2;
    o.refine = true;
    o.refine_from_initial = true;
    const Report fixed = Evaluate({station}, model, o, [](const std::string&) {});
    o.refine_options.estimate_road_offset = true;
    const Report r = Evaluate({station}, model, o, [](const std::string&) {});
    ASSERT_EQ(fixed.refine_road_offsets_m, std::vector<double>{0.5});
    ASSERT_EQ(r.refine_road_offsets_m.size(), 1u);
    EXPECT_NEAR(r.refine_road_offsets_m[0], height_m, 0.15);
    const double tilt_fixed = fixed.stages[EvalStage::kRefined].mean.tilt_deg;
    const double tilt = r.stages[EvalStage::kRefined].mean.tilt_deg;
    EXPECT_LT(tilt, 0.7 * tilt_fixed);
    std::cout << "reflections at " << height_m << " m: estimated " << r.refine_road_offsets_m[0]
              << " m; refined tilt " << tilt_fixed << " deg at 0.5 m, " << tilt
              << " deg at the estimate\n";
  }
}

// The tests of the stage "refined" above run on frames of one image, where the refinement has
// nothing to turn. Here it runs on a real station's frames from each sample's decalibrated
// extrinsic (within 0.8 deg): it must take most of the tilt and pan error away, so an eval that
// dropped or ignored the refinement fails. The cascade (an untrained model) is reported beside
// it, unchanged.
TEST_F(EvalTest, RefinementAloneCorrectsTheSamplesOfARealStation) {
  const std::string model = TinyModel(RotationsWithin(0.8));
  const std::string station = RealStation(dir_);
  EvalOptions o;
  o.threads = 2;
  o.seed = 2;
  const Report plain = Evaluate({station}, model, o, [](const std::string&) {});
  o.refine = true;
  o.refine_from_initial = true;
  const Report r = Evaluate({station}, model, o, [](const std::string&) {});
  ASSERT_GT(r.samples, 30);
  EXPECT_TRUE(r.refined_from_initial);
  const Summary& initial = r.stages[EvalStage::kInitial];
  const Summary& refined = r.stages[EvalStage::kRefined];
  EXPECT_EQ(initial.mean.total_deg, plain.stages[EvalStage::kInitial].mean.total_deg);
  EXPECT_EQ(r.stages[EvalStage::kFine].mean.total_deg,
            plain.stages[EvalStage::kFine].mean.total_deg);
  EXPECT_LT(refined.mean.tilt_deg, 0.4 * initial.mean.tilt_deg);
  EXPECT_LT(refined.mean.pan_deg, 0.6 * initial.mean.pan_deg);
  EXPECT_LT(refined.mean.total_deg, initial.mean.total_deg);
  // The trust check on each frame's fit (EvalOptions::refine_accept_ratio, 0.9 by default): a
  // refinement stands only where its RMS distance to the edges fell below 0.9x its start's;
  // elsewhere the start (here the decalibrated extrinsic) stands. Against an evaluation that
  // keeps every refinement, sample by sample.
  EvalOptions all = o;
  all.refine_accept_ratio = 0;
  const Report every = Evaluate({station}, model, all, [](const std::string&) {});
  ASSERT_EQ(every.samples, r.samples);
  EXPECT_EQ(every.refinements_kept, every.samples);
  // No refinement undoes more decalibration than the model was trained for (+-0.8 deg here): the
  // turn from each start, initial error minus refined error axis by axis (to first order), stays
  // within it, where one frame's edges alone would pull some rolls degrees further.
  double largest_turn_deg = 0;
  for (long i = 0; i < every.samples; ++i) {
    const RotationError& from = every.errors[EvalStage::kInitial][i];
    const RotationError& to = every.errors[EvalStage::kRefined][i];
    for (double turn :
         {from.tilt_deg - to.tilt_deg, from.pan_deg - to.pan_deg, from.roll_deg - to.roll_deg})
      largest_turn_deg = std::max(largest_turn_deg, std::abs(turn));
  }
  EXPECT_LT(largest_turn_deg, 0.8 + 0.05);
  long kept = 0;
  for (long i = 0; i < r.samples; ++i) {
    const bool keep = r.sample_refine_rms_px[i] < 0.9 * r.sample_refine_initial_rms_px[i];
    kept += keep;
    EXPECT_DOUBLE_EQ(
        r.errors[EvalStage::kRefined][i].total_deg,
        (keep ? every.errors[EvalStage::kRefined] : r.errors[EvalStage::kInitial])[i].total_deg)
        << i;
  }
  EXPECT_EQ(r.refinements_kept, kept);
  EXPECT_GT(kept, r.samples / 2);
  std::cout << kept << " of " << r.samples << " refinements kept\n";
  WriteReport(r, (dir_ / "alone").string());
  EXPECT_NE(ReadWholeFile((dir_ / "alone/report.md").string())
                .find("\"refined\" is the refinement alone, from each sample's decalibrated"),
            std::string::npos);

  // calibrate over the station from a known decalibration: the refinement from the given
  // extrinsic must take tilt and pan well below it, and the file must say what it turned.
  const Dataset d = Dataset::Open(station);
  const Eigen::Isometry3d truth(d.rig(0).T_camera_radar);
  Decalibration dec;
  dec.angles = {0.6, -0.5, 0.3};
  const Eigen::Isometry3d current = Decalibrate(dec, truth);
  CalibrateOptions c;
  c.current = &current;
  c.threads = 2;
  c.refine = true;
  c.refine_from_given = true;
  c.refine_options.background_frames = 40;
  const Calibration cal = Calibrate({station}, model, c, [](const std::string&) {});
  ASSERT_TRUE(cal.refined);
  const RotationError before = RotationErrorDeg(current.linear(), truth.linear());
  const RotationError after = RotationErrorDeg(cal.T_camera_radar.linear(), truth.linear());
  EXPECT_LT(after.tilt_deg, 0.3 * before.tilt_deg) << before.tilt_deg << " -> " << after.tilt_deg;
  EXPECT_LT(after.pan_deg, 0.5 * before.pan_deg) << before.pan_deg << " -> " << after.pan_deg;
  EXPECT_LT(cal.refine_final_rms_px, cal.refine_initial_rms_px);
  // The whole correction is the refinement's: the cascade's average was not applied.
  EXPECT_LT(
      (cal.T_camera_radar.linear() - RotationFromTiltPanRoll(cal.refinement) * current.linear())
          .cwiseAbs()
          .maxCoeff(),
      1e-9);
}

// Every shipped model's card promises figures a user can check: each of its `checks` is
// regenerated here (the same scenario and seed give the same data) and evaluated, and the mean
// total error of the named stage must be the card's within its tolerance. A generator, network
// or evaluation change that moves a shipped model's figures fails this test. Skipped when
// nothing is shipped.
TEST_F(EvalTest, ShippedModelsReproduceTheirCards) {
  const std::vector<std::string> names = train::ShippedModelNames();
  if (names.empty()) GTEST_SKIP() << "no shipped models in " << train::ShippedModelDir();
  int checked = 0;
  for (const std::string& name : names) {
    const train::ModelCard card = train::ReadModelCard(train::ResolveModel(name));
    for (std::size_t k = 0; k < card.checks.size(); ++k) {
      const train::CardCheck& c = card.checks[k];
      SCOPED_TRACE(name + " check " + std::to_string(k) + " on " + c.scenario);
      const fs::path data = dir_ / (name + "-" + std::to_string(k));
      ScenarioFile file = ScenarioFile::Open(c.scenario);
      file.Set("sampling.seed=" + std::to_string(c.seed));
      file.Set("sampling.episodes=" + std::to_string(c.episodes));
      file.Set("sampling.frames_per_episode=" + std::to_string(c.frames));
      synth::Generate(file, data.string(), {}, {});
      EvalOptions o;
      o.threads = 2;
      o.seed = c.eval_seed;
      o.protocol = c.protocol == "static" ? Protocol::kStatic : Protocol::kRandom;
      const Report r = Evaluate({data.string()}, name, o, [](const std::string&) {});
      const EvalStage stage = c.stage == "coarse"    ? EvalStage::kCoarse
                              : c.stage == "initial" ? EvalStage::kInitial
                                                     : EvalStage::kFine;
      EXPECT_NEAR(r.stages[stage].mean.total_deg, c.total_deg, c.tolerance_deg);
      std::cout << name << " check " << k << " (" << c.scenario << ", seed " << c.seed
                << "): " << r.stages[stage].mean.total_deg << " deg, the card " << c.total_deg
                << " +- " << c.tolerance_deg << "\n";
      ++checked;
    }
  }
  EXPECT_GT(checked, 0) << "shipped models without a check on their card";
}

TEST_F(EvalTest, StationsOfATestSetGetTheirBiasAndWhatItFollows) {
  const std::string model = TinyModel();
  const fs::path data = dir_ / "stations";
  {
    DatasetInfo info;
    info.fingerprint = "stations";
    DatasetWriter w(data.string(), info);
    Rng rng(9);
    cv::RNG noise(9);
    for (int k = 0; k < 6; ++k) {
      RigRecord rig;
      rig.id = k;
      rig.camera =
          CameraRecord::From(CameraModel::FromFocalLength(25, 5.86, 1920, 1200).Rescaled(96, 60));
      rig.T_camera_radar.topLeftCorner<3, 3>() =
          RotationFromTiltPanRoll({0.4 * k, 0, 0}) *
          (Eigen::Matrix3d() << 0, -1, 0, 0, 0, -1, 1, 0, 0).finished();
      rig.drawn = {{"station.camera.pose.pitch_deg", std::to_string(4 + 0.5 * k)},
                   {"road.alignment", k % 2 ? "arc" : "straight"},
                   {"road.lane_width_m", "3.5"}};
      w.PutRig(rig);
      for (int f = 0; f < 3; ++f) {
        cv::Mat image(60, 96, CV_8UC3);
        noise.fill(image, cv::RNG::UNIFORM, 0, 255);
        std::vector<RadarRecord> radar(40);
        for (auto& r : radar)
          r.position_m = {rng.Uniform(60, 200), rng.Uniform(-6, 6), rng.Uniform(-2, 1)};
        w.WriteFrame(
            {"s" + std::to_string(k) + "-" + std::to_string(f), 1.0 * f, k, "", "", "", "", {}, {}},
            image, radar, nullptr);
      }
    }
  }
  EvalOptions o;
  o.threads = 1;
  const Report r = Evaluate({data.string()}, model, o, [](const std::string&) {});
  ASSERT_EQ(r.stations.size(), 6u);
  long samples = 0;
  for (const StationErrors& st : r.stations) samples += st.samples;
  EXPECT_EQ(samples, r.samples);
  ASSERT_EQ(r.bias_correlations.size(), 1u);  // the text and the constant are no numbers to follow
  EXPECT_EQ(r.bias_correlations[0].path, "station.camera.pose.pitch_deg");
  WriteReport(r, (dir_ / "report").string());
  const CsvTable csv = CsvTable::Read((dir_ / "report/stations.csv").string());
  ASSERT_EQ(csv.rows(), 6u);
  const int pitch = csv.Column("station.camera.pose.pitch_deg"),
            bias = csv.Column("fine_tilt_bias_deg");
  ASSERT_GE(pitch, 0);
  ASSERT_GE(bias, 0);
  EXPECT_EQ(csv.Text(1, csv.Column("road.alignment")), "arc");
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < 6; ++k) mx += csv.Number(k, pitch) / 6, my += csv.Number(k, bias) / 6;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    const double dx = csv.Number(k, pitch) - mx, dy = csv.Number(k, bias) - my;
    sxy += dx * dy, sxx += dx * dx, syy += dy * dy;
  }
  EXPECT_NEAR(r.bias_correlations[0].r.tilt_deg, sxy / std::sqrt(sxx * syy), 1e-3);
  EXPECT_NEAR(r.bias_correlations[0].slope.tilt_deg, sxy / sxx, 1e-3);
  std::ifstream in(dir_ / "report/report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["stations"].size(), 6u);
  EXPECT_EQ(j["bias_correlations"][0]["path"], "station.camera.pose.pitch_deg");
  EXPECT_NE(ReadWholeFile((dir_ / "report/report.md").string())
                .find("What the stations' fine bias follows"),
            std::string::npos);
}

// Each sample's detections in the image are reported, and the fine error by fifths of the samples
// ordered by them: bins that partition the samples, recomputed here from samples.csv.
TEST_F(EvalTest, RandomProtocolGivesTheErrorAgainstTheDetectionsInTheImage) {
  const std::string model = TinyModel();
  // Frame f has 12 + f detections, 12 to 51.
  const std::string data = test::MakeTinyDataset(dir_ / "counts", 40, 12, 4, 1);
  const auto points_of = [](const std::string& frame) { return 12 + std::stoi(frame.substr(1)); };
  EvalOptions o;
  o.threads = 1;
  const Report r = Evaluate({data}, model, o, [](const std::string&) {});
  ASSERT_GE(r.samples, 25);
  ASSERT_EQ(r.sample_detections.size(), static_cast<std::size_t>(r.samples));
  for (std::size_t i = 0; i < r.sample_detections.size(); ++i) {
    EXPECT_GE(r.sample_detections[i], 10);  // the paper's filter
    EXPECT_LE(r.sample_detections[i], points_of(r.sample_frames[i]));
  }
  ASSERT_GE(r.by_detections.size(), 3u);
  long binned = 0;
  for (std::size_t k = 0; k < r.by_detections.size(); ++k) {
    const DetectionBin& b = r.by_detections[k];
    EXPECT_LE(b.min_detections, b.max_detections);
    if (k > 0) {
      EXPECT_GT(b.min_detections, r.by_detections[k - 1].max_detections);
    }
    binned += b.samples;
  }
  EXPECT_EQ(binned, r.samples);

  WriteReport(r, (dir_ / "report").string());
  const CsvTable csv = CsvTable::Read((dir_ / "report/samples.csv").string());
  ASSERT_EQ(csv.rows(), static_cast<std::size_t>(r.samples));
  const int n = csv.Column("detections"), tilt = csv.Column("fine_tilt_deg");
  for (const DetectionBin& b : r.by_detections) {
    double bias = 0, mean = 0;
    long count = 0;
    for (std::size_t i = 0; i < csv.rows(); ++i) {
      if (csv.Number(i, n) < b.min_detections || csv.Number(i, n) > b.max_detections) continue;
      bias += csv.Number(i, tilt), mean += std::abs(csv.Number(i, tilt)), ++count;
    }
    ASSERT_EQ(count, b.samples);
    EXPECT_NEAR(b.bias.tilt_deg, bias / count, 1e-3);
    EXPECT_NEAR(b.mean.tilt_deg, mean / count, 1e-3);
  }
  double mx = 0, my = 0;
  const double rows = static_cast<double>(csv.rows());
  for (std::size_t i = 0; i < csv.rows(); ++i)
    mx += csv.Number(i, n) / rows, my += csv.Number(i, tilt) / rows;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < csv.rows(); ++i)
    sxy += (csv.Number(i, n) - mx) * (csv.Number(i, tilt) - my),
        sxx += (csv.Number(i, n) - mx) * (csv.Number(i, n) - mx);
  EXPECT_NEAR(r.detections_slope.tilt_deg, sxy / sxx, 1e-4);
  std::ifstream in(dir_ / "report/report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["by_detections"]["bins"].size(), r.by_detections.size());
  EXPECT_NEAR(j["by_detections"]["slope"]["tilt"].get<double>(), r.detections_slope.tilt_deg, 1e-9);
  EXPECT_NE(ReadWholeFile((dir_ / "report/report.md").string())
                .find("Fine stage against the detections in the image"),
            std::string::npos);
}

// The slope of a stage's signed error on the initial one is the share of the decalibration it
// leaves: a cascade that undoes 70 % of every angle leaves 0.3 of it, whatever the bias.
GTEST_TEST(Metrics, ResidualSlopeIsTheShareOfTheDecalibrationLeft) {
  Rng rng(3);
  std::vector<TiltPanRoll> initial, fine;
  double mean_tilt = 0;
  for (int i = 0; i < 200; ++i) {
    const TiltPanRoll a{rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-5, 5)};
    initial.push_back(a);
    fine.push_back({0.3 * a.tilt_deg + 0.5, 0.3 * a.pan_deg - 0.2, a.roll_deg});
    mean_tilt += fine.back().tilt_deg / 200;
  }
  const SignedErrorSummary s = SummariseSigned(initial, fine);
  EXPECT_NEAR(s.residual_slope.tilt_deg, 0.3, 1e-9);
  EXPECT_NEAR(s.residual_slope.pan_deg, 0.3, 1e-9);
  EXPECT_NEAR(s.residual_slope.roll_deg, 1.0, 1e-9);
  EXPECT_NEAR(s.bias.tilt_deg, mean_tilt, 1e-12);
  // Nothing to fit against: no slope rather than a division by zero.
  EXPECT_EQ(SummariseSigned({{1, 2, 3}, {1, 2, 3}}, {{0, 0, 0}, {1, 1, 1}}).residual_slope.tilt_deg,
            0.0);
}

TEST_F(EvalTest, StaticAndTemporalProtocolsAverageOverSamples) {
  // Decalibrations of at most 3 degrees keep every detection of the tiny dataset in the image,
  // so each one has a sample in every frame whatever the seed draws.
  DecalibrationOptions small;
  small.tilt_min_deg = small.pan_min_deg = small.roll_min_deg = -3;
  small.tilt_max_deg = small.pan_max_deg = small.roll_max_deg = 3;
  const std::string model = TinyModel(small);
  const std::string test = MakeDataset("test", 8, 3);
  EvalOptions o;
  o.threads = 1;
  o.protocol = Protocol::kTemporal;
  o.decalibrations = 3;
  o.windows = {1, 4};
  const Report r = Evaluate({test}, model, o, [](const std::string&) {});
  // One error per decalibration, each the mean over its samples.
  ASSERT_EQ(r.errors[EvalStage::kInitial].size(), 3u);
  EXPECT_EQ(r.samples, 24);
  ASSERT_EQ(r.temporal.size(), 2u);
  EXPECT_EQ(r.temporal[0].first, 1);
  // One error per decalibration for every window length, as for the static stages (8 windows of
  // one frame or 2 of four frames per decalibration, averaged).
  EXPECT_EQ(r.temporal[0].second.count, 3);
  EXPECT_EQ(r.temporal[1].second.count, 3);
  // A window of one frame applies each frame's own correction: the static fine error exactly.
  const RotationError& one = r.temporal[0].second.mean;
  const RotationError& fine = r.stages[EvalStage::kFine].mean;
  EXPECT_NEAR(one.tilt_deg, fine.tilt_deg, 1e-6);
  EXPECT_NEAR(one.pan_deg, fine.pan_deg, 1e-6);
  EXPECT_NEAR(one.roll_deg, fine.roll_deg, 1e-6);
  EXPECT_NEAR(one.total_deg, fine.total_deg, 1e-6);
  WriteReport(r, (dir_ / "report").string());
  EXPECT_TRUE(fs::exists(dir_ / "report/report.md"));
  // per_decalibration.csv: each decalibration's initial signed error is the decalibration
  // applied (it acts on the camera side of the true extrinsic).
  const CsvTable csv = CsvTable::Read((dir_ / "report/per_decalibration.csv").string());
  ASSERT_EQ(csv.rows(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(csv.Number(k, csv.Column("samples")), 8);
    EXPECT_NEAR(csv.Number(k, csv.Column("applied_tilt_deg")),
                r.signed_errors[EvalStage::kInitial][k].tilt_deg, 1e-3);
    EXPECT_NEAR(csv.Number(k, csv.Column("applied_roll_deg")),
                r.signed_errors[EvalStage::kInitial][k].roll_deg, 1e-3);
    EXPECT_LE(std::abs(csv.Number(k, csv.Column("applied_pan_deg"))), 3.0);
    EXPECT_LE(std::abs(csv.Number(k, csv.Column("fine_tilt_signed_deg"))),
              csv.Number(k, csv.Column("fine_tilt_deg")) + 1e-3);
  }
  EXPECT_NEAR(r.residual_slope[EvalStage::kInitial].tilt_deg, 1.0, 1e-9);
  EXPECT_NEAR(r.residual_slope[EvalStage::kInitial].roll_deg, 1.0, 1e-9);
  EXPECT_TRUE(fs::exists(dir_ / "report/static.png"));
  EXPECT_TRUE(fs::exists(dir_ / "report/temporal.png"));
}

// The refinement comes after the averaged correction and is part of it: the written extrinsic
// is the whole correction applied to the given one, and the file says what the refinement
// turned. (Its accuracy: refine/'s test, bench/refine.)
TEST_F(EvalTest, CalibrateRefinesAfterTheCascadeAndSaysByHowMuch) {
  const std::string model = TinyModel();
  const std::string station = test::MakeTinyDataset(dir_ / "fixed", 6, 40, 5, 0, true);
  const Dataset d = Dataset::Open(station);
  const Eigen::Isometry3d truth(d.rig(0).T_camera_radar);
  Decalibration dec;
  dec.angles = {2.0, -3.0, 1.0};
  const Eigen::Isometry3d current = Decalibrate(dec, truth);
  CalibrateOptions options;
  options.current = &current;
  options.threads = 1;
  options.trust_margin_deg = 180;
  const Calibration plain = Calibrate({station}, model, options, [](const std::string&) {});
  options.refine = true;
  options.refine_options.background_frames = 5;
  options.refine_frames = 4;
  const Calibration c = Calibrate({station}, model, options, [](const std::string&) {});
  EXPECT_FALSE(plain.refined);
  ASSERT_TRUE(c.refined);
  EXPECT_EQ(c.refine_frames, 4);
  EXPECT_EQ(c.frames_used, plain.frames_used);
  // Refinement applied on top of the cascade's averaged correction.
  EXPECT_LT((c.T_camera_radar.linear() -
             RotationFromTiltPanRoll(c.refinement) * plain.T_camera_radar.linear())
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_LT((c.T_camera_radar.linear() - RotationFromTiltPanRoll(c.correction) * current.linear())
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_LE(c.refine_final_rms_px, c.refine_initial_rms_px);
  const fs::path out = dir_ / "refined.yaml";
  WriteCalibration(c, out.string());
  const std::string yaml = ReadWholeFile(out.string());
  EXPECT_NE(yaml.find("refinement_tilt_pan_roll_deg: ["), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("refine_frames: 4"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("refine_road_offset_m: " + FormatNumber(c.refine_road_offset_m)),
            std::string::npos)
      << yaml;
  WriteCalibration(plain, out.string());
  EXPECT_EQ(ReadWholeFile(out.string()).find("refine"), std::string::npos);

  options.refine_frames = 0;
  EXPECT_THROW(Calibrate({station}, model, options, [](const std::string&) {}), Error);
}

TEST_F(EvalTest, CalibrateAveragesTheCorrectionsOfAStation) {
  const std::string model = TinyModel();
  const std::string station = MakeDataset("station", 6, 5);
  DatasetInfo info;
  const Dataset d = Dataset::Open(station);
  const Eigen::Isometry3d truth(d.rig(0).T_camera_radar);
  Decalibration dec;
  dec.angles = {2.0, -3.0, 1.0};
  const Eigen::Isometry3d current = Decalibrate(dec, truth);
  CalibrateOptions options;
  options.current = &current;
  options.threads = 1;
  options.trust_margin_deg = 180;  // a model of one tiny epoch; its trust is tested below
  const Calibration c = Calibrate({station}, model, options, [](const std::string&) {});
  EXPECT_EQ(c.frames_used, 6);
  EXPECT_TRUE(c.trusted);
  // The result is the averaged correction applied to the given extrinsic.
  EXPECT_LT((c.T_camera_radar.linear() - RotationFromTiltPanRoll(c.correction) * current.linear())
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_GE(c.spread_max_deg, c.spread_mean_deg);
  const fs::path out = dir_ / "corrected.yaml";
  WriteCalibration(c, out.string());
  std::ifstream in(out);
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(yaml.find("T_camera_radar:"), std::string::npos);
  EXPECT_NE(yaml.find("frames_used: 6"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("standard_error_deg: {tilt: "), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("model: \"" + model + "\""), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("restart_pairs: 0"), std::string::npos) << yaml;
  // The per-frame corrections computed here, frame by frame through the model, averaged as the
  // chordal mean (the rotation nearest to the sum of their matrices, by SVD): the calibration's
  // correction; the standard error per axis is their RMS deviation from it over sqrt(6).
  const std::vector<Eigen::Matrix3d> per_frame =
      PerFrameCorrections(model, d, [&](const FrameEntry&) { return current; });
  const Eigen::Matrix3d mean = ChordalMean(per_frame);
  EXPECT_LT((RotationFromTiltPanRoll(c.correction) - mean).cwiseAbs().maxCoeff(), 1e-6);
  double sq[3] = {0, 0, 0};
  for (const Eigen::Matrix3d& R : per_frame) {
    const TiltPanRoll a = TiltPanRollFromRotation(R * mean.transpose());
    sq[0] += a.tilt_deg * a.tilt_deg, sq[1] += a.pan_deg * a.pan_deg,
        sq[2] += a.roll_deg * a.roll_deg;
  }
  EXPECT_NEAR(c.standard_error_deg.tilt_deg, std::sqrt(sq[0] / 6) / std::sqrt(6.0), 1e-4);
  EXPECT_NEAR(c.standard_error_deg.pan_deg, std::sqrt(sq[1] / 6) / std::sqrt(6.0), 1e-4);
  EXPECT_NEAR(c.standard_error_deg.roll_deg, std::sqrt(sq[2] / 6) / std::sqrt(6.0), 1e-4);
  EXPECT_GT(c.standard_error_deg.pan_deg, 0.01);
  // The same calibration as OpenCV reads it.
  const fs::path cv_out = dir_ / "corrected-opencv.yaml";
  WriteCalibration(c, cv_out.string(), false, ExtrinsicFormat::kOpenCv);
  cv::FileStorage fs(cv_out.string(), cv::FileStorage::READ);
  cv::Mat R;
  fs["R"] >> R;
  ASSERT_EQ(R.rows, 3);
  EXPECT_EQ(R.at<double>(1, 2), c.T_camera_radar.linear()(1, 2));
  // Recorded data has no truth to measure the result against.
  EXPECT_FALSE(c.has_truth);
  EXPECT_EQ(yaml.find("error_corrected_deg"), std::string::npos) << yaml;
}

// A model trained on no decalibration at all (every range [0, 0]) has never seen any: with no
// margin each of its estimates implies one it was not trained on, so calibrate must refuse the
// result (unless forced) and the eval report must count every sample; a wide margin trusts all.
// A drive: every frame has its own extrinsic. Calibrating it from a known camera-side
// decalibration corrects each frame's decalibrated extrinsic; the correction is the chordal mean
// of the per-frame corrections computed here frame by frame, and the error after it is that of
// the correction applied to the decalibration (the same on every frame). A station's
// --extrinsic is refused for a drive; a station takes --decalibrate as it takes --extrinsic.
TEST_F(EvalTest, CalibrateADriveFromAKnownDecalibration) {
  const std::string model = TinyModel();
  const std::string drive = test::MakeTinyDataset(dir_ / "drive", 6, 40, 5, 0, false, true);
  const Dataset d = Dataset::Open(drive);
  ASSERT_EQ(d.info().rigs.size(), 7u);  // the episode's and one per frame
  const TiltPanRoll angles{2.0, -3.0, 1.0};
  CalibrateOptions o;
  o.threads = 1;
  o.trust_margin_deg = 180;
  o.drive_decalibration = &angles;
  const Calibration c = Calibrate({drive}, model, o, [](const std::string&) {});
  EXPECT_TRUE(c.drive);
  EXPECT_TRUE(c.has_truth);
  EXPECT_EQ(c.frames_used, 6);
  Decalibration dec;
  dec.angles = angles;
  const Eigen::Matrix3d mean = ChordalMean(PerFrameCorrections(model, d, [&](const FrameEntry& e) {
    return Decalibrate(dec, Eigen::Isometry3d(d.rig(e.rig_id).T_camera_radar));
  }));
  EXPECT_LT((RotationFromTiltPanRoll(c.correction) - mean).cwiseAbs().maxCoeff(), 1e-6);
  const Eigen::Isometry3d first(d.rig(d.frames()[0].rig_id).T_camera_radar);
  const RotationError before = RotationErrorDeg(Decalibrate(dec, first).linear(), first.linear());
  EXPECT_NEAR(before.tilt_deg, 2.0, 1e-9);
  EXPECT_NEAR(c.initial_error.total_deg, before.total_deg, 1e-9);
  const RotationError after =
      RotationErrorDeg(mean * Decalibrate(dec, first).linear(), first.linear());
  EXPECT_NEAR(c.corrected_error.total_deg, after.total_deg, 1e-4);
  WriteCalibration(c, (dir_ / "drive.yaml").string());
  EXPECT_NE(ReadWholeFile((dir_ / "drive.yaml").string()).find("\ndrive: true\n"),
            std::string::npos);

  const Eigen::Isometry3d current = first;
  CalibrateOptions station = o;
  station.drive_decalibration = nullptr;
  station.current = &current;
  EXPECT_THROW(Calibrate({drive}, model, station, [](const std::string&) {}), Error);
  o.refine = true;
  EXPECT_THROW(Calibrate({drive}, model, o, [](const std::string&) {}), Error);
  // A station from a known decalibration of its own extrinsic: the same as --extrinsic with it.
  CalibrateOptions fixed = o;
  fixed.refine = false;
  const std::string fixed_data = MakeDataset("station", 4, 5);
  const Calibration known = Calibrate({fixed_data}, model, fixed, [](const std::string&) {});
  const Eigen::Isometry3d given =
      Decalibrate(dec, Eigen::Isometry3d(Dataset::Open(fixed_data).rig(0).T_camera_radar));
  CalibrateOptions as_file = fixed;
  as_file.drive_decalibration = nullptr;
  as_file.current = &given;
  const Calibration same = Calibrate({fixed_data}, model, as_file, [](const std::string&) {});
  EXPECT_FALSE(known.drive);
  EXPECT_TRUE(known.T_camera_radar.isApprox(same.T_camera_radar, 1e-12));
  EXPECT_NEAR(known.initial_error.total_deg, before.total_deg, 1e-9);
  fixed.current = &given;  // both
  EXPECT_THROW(Calibrate({fixed_data}, model, fixed, [](const std::string&) {}), Error);
}

// A drive of ego-nuscenes (SUMO, OSMesa, the radar model with its range rates; 14 frames 0.5 s
// apart at 960x540: radcam's flat-shaded world has too few features to match at the network's
// 480x270): the car's motion gives the rig's true pan back and a pan decalibration as its
// negative; calibrate --pan-from-motion turns the shipped cascade's average by it, which leaves
// the pan right. A station does not move: an error.
TEST_F(EvalTest, ThePanFromTheMotionUndoesAPanDecalibrationOfADrive) {
  const fs::path drive = dir_ / "ego-drive";
  ScenarioFile file = ScenarioFile::Open("ego-nuscenes");
  for (const char* set :
       {"sampling.episodes=1", "sampling.frames_per_episode=14", "sampling.image_width_px=960",
        "sampling.image_height_px=540", "ego.desired_speed_kmh=40"}) {
    file.Set(set);
  }
  synth::Generate(file, drive.string(), {}, {});
  const Dataset d = Dataset::Open(drive.string());
  auto truth = [&](const FrameEntry& e) {
    return Eigen::Matrix3d(d.rig(e.rig_id).T_camera_radar.topLeftCorner<3, 3>());
  };
  const refine::MotionPanOptions mo;
  const refine::MotionPanSummary right = refine::EstimateMotionPan(d, d.frames(), truth, mo);
  EXPECT_GE(right.pairs.size(), 8u) << right.Report();
  EXPECT_LT(std::abs(right.pan_deg), 0.3) << right.Report();
  for (double pan : {3.0, -2.0}) {
    const Eigen::Matrix3d turn = RotationFromTiltPanRoll({0, pan, 0});
    const refine::MotionPanSummary off = refine::EstimateMotionPan(
        d, d.frames(), [&](const FrameEntry& e) { return Eigen::Matrix3d(turn * truth(e)); }, mo);
    EXPECT_NEAR(off.pan_deg, -pan, 0.3) << off.Report();
  }

  const std::string model = "ego-nuscenes";
  const TiltPanRoll angles{1.0, -3.0, 1.0};
  CalibrateOptions o;
  o.threads = 2;
  o.drive_decalibration = &angles;
  const Calibration cascade = Calibrate({drive.string()}, model, o, [](const std::string&) {});
  o.pan_from_motion = true;
  const Calibration c = Calibrate({drive.string()}, model, o, [](const std::string&) {});
  EXPECT_FALSE(cascade.motion_panned);
  ASSERT_TRUE(c.motion_panned);
  EXPECT_GE(c.motion_pan.pairs.size(), 8u) << c.motion_pan.Report();
  const Eigen::Matrix3d panned = RotationFromTiltPanRoll({0, c.motion_pan.pan_deg, 0}) *
                                 RotationFromTiltPanRoll(cascade.correction);
  EXPECT_LT((RotationFromTiltPanRoll(c.correction) - panned).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(c.corrected_error.pan_deg, 0.3) << c.motion_pan.Report();
  o.roll_from_verticals = true;
  const Calibration upright = Calibrate({drive.string()}, model, o, [](const std::string&) {});
  ASSERT_TRUE(upright.rolled_by_verticals);
  EXPECT_GE(upright.verticals_frames * 2, static_cast<long>(d.frames().size()));
  EXPECT_LT(upright.corrected_error.roll_deg, 0.5 * c.corrected_error.roll_deg);  // 0.28 -> 0.01
  EXPECT_LT(upright.corrected_error.roll_deg, 0.15);
  EXPECT_LT(std::abs(upright.corrected_error.pan_deg - c.corrected_error.pan_deg), 0.1);
  WriteCalibration(upright, (dir_ / "upright.yaml").string());
  EXPECT_NE(ReadWholeFile((dir_ / "upright.yaml").string()).find("\nroll_from_verticals_deg: "),
            std::string::npos);
  std::printf("drive roll: the cascade's %.2f, from the verticals of %ld frames %.2f deg\n",
              c.corrected_error.roll_deg, upright.verticals_frames,
              upright.corrected_error.roll_deg);
  o.roll_from_verticals = false;
  WriteCalibration(c, (dir_ / "panned.yaml").string());
  EXPECT_NE(ReadWholeFile((dir_ / "panned.yaml").string()).find("\npan_from_motion_deg: "),
            std::string::npos);

  // Per frame (eval --pan-from-motion): each sample's fine estimate turned by the pan its own
  // pair of frames asks for; tilt and roll stay the cascade's.
  EvalOptions eo;
  eo.threads = 2;
  eo.pan_from_motion = true;
  const Report per_frame = Evaluate({drive.string()}, model, eo, [](const std::string&) {});
  ASSERT_TRUE(per_frame.refined_by_motion);
  const Summary& fine = per_frame.stages[EvalStage::kFine];
  const Summary& panned_frames = per_frame.stages[EvalStage::kRefined];
  ASSERT_EQ(panned_frames.count, per_frame.samples);
  EXPECT_GE(per_frame.refinements_kept * 3, per_frame.samples * 2);
  EXPECT_LT(panned_frames.mean.pan_deg, 0.8 * fine.mean.pan_deg)  // 1.14 -> 0.76 when written
      << "fine pan " << fine.mean.pan_deg << ", panned " << panned_frames.mean.pan_deg;
  EXPECT_NEAR(panned_frames.mean.tilt_deg, fine.mean.tilt_deg, 0.1);
  EXPECT_NEAR(panned_frames.mean.roll_deg, fine.mean.roll_deg, 0.1);
  std::printf("per frame from the motion: fine pan %.2f -> %.2f deg, %ld of %ld samples panned\n",
              fine.mean.pan_deg, panned_frames.mean.pan_deg, per_frame.refinements_kept,
              per_frame.samples);

  // The world's verticals (poles, posts, buildings beside the street) give each frame's roll:
  // with --roll-from-verticals too, roll drops where the pan from the motion leaves it.
  eo.roll_from_verticals = true;
  const Report rolled = Evaluate({drive.string()}, model, eo, [](const std::string&) {});
  ASSERT_TRUE(rolled.refined_by_verticals);
  const Summary& rolled_frames = rolled.stages[EvalStage::kRefined];
  EXPECT_GE(rolled.rolled_by_verticals * 2, rolled.samples);
  EXPECT_LT(rolled_frames.mean.roll_deg, 0.5 * panned_frames.mean.roll_deg)
      << "panned roll " << panned_frames.mean.roll_deg << ", rolled "
      << rolled_frames.mean.roll_deg;
  EXPECT_NEAR(rolled_frames.mean.pan_deg, panned_frames.mean.pan_deg, 0.15);
  std::printf("per frame from the verticals: roll %.2f -> %.2f deg, %ld of %ld samples rolled\n",
              panned_frames.mean.roll_deg, rolled_frames.mean.roll_deg, rolled.rolled_by_verticals,
              rolled.samples);
  WriteReport(rolled, (dir_ / "rolled").string());
  EXPECT_NE(ReadWholeFile((dir_ / "rolled/report.md").string())
                .find("turned in roll until the radar's world up lands on its image's verticals"),
            std::string::npos);
  eo.roll_from_verticals = false;

  const std::string station = RealStation(dir_);
  auto refused_on_the_station = [&](const std::function<void()>& run, const char* what) {
    try {
      run();
      ADD_FAILURE() << what << " ran on a fixed station";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(station + ": --pan-from-motion needs a drive"),
                std::string::npos)
          << e.what();
    }
  };
  refused_on_the_station([&] { Evaluate({station}, "a9-gantry", eo, [](const std::string&) {}); },
                         "eval --pan-from-motion");
  o.drive_decalibration = nullptr;
  refused_on_the_station([&] { Calibrate({station}, "a9-gantry", o, [](const std::string&) {}); },
                         "calibrate --pan-from-motion");
  eo.refine = true;
  EXPECT_THROW(Evaluate({drive.string()}, model, eo, [](const std::string&) {}), Error);
  eo.pan_from_motion = false;
  eo.roll_from_verticals = true;
  try {
    Evaluate({drive.string()}, model, eo, [](const std::string&) {});
    ADD_FAILURE() << "--refine ran with --roll-from-verticals";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--refine"), std::string::npos) << e.what();
  }
}

TEST_F(EvalTest, CorrectionsOutsideTheTrainedRangeAreFlaggedAndNotWritten) {
  DecalibrationOptions none;
  none.tilt_min_deg = none.tilt_max_deg = none.pan_min_deg = none.pan_max_deg = 0;
  none.roll_min_deg = none.roll_max_deg = 0;
  const std::string model = TinyModel(none);
  const std::string station = MakeDataset("station", 6, 5);
  const Eigen::Isometry3d truth(Dataset::Open(station).rig(0).T_camera_radar);
  Decalibration dec;
  dec.angles = {2.0, -3.0, 1.0};
  const Eigen::Isometry3d current = Decalibrate(dec, truth);
  CalibrateOptions strict;
  strict.current = &current;
  strict.threads = 1;
  strict.trust_margin_deg = 0;
  const Calibration c = Calibrate({station}, model, strict, [](const std::string&) {});
  EXPECT_FALSE(c.trusted);
  EXPECT_EQ(c.frames_outside_trained_range, 6);
  EXPECT_NE(c.why_not_trusted.find("outside the range the model was trained on (tilt [0, 0], "
                                   "pan [0, 0], roll [0, 0] deg, + 0 deg)"),
            std::string::npos)
      << c.why_not_trusted;
  const fs::path out = dir_ / "corrected.yaml";
  try {
    WriteCalibration(c, out.string());
    FAIL() << "an untrusted correction was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(out.string() + " not written: "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  WriteCalibration(c, out.string(), /*force=*/true);
  std::ifstream in(out);
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(yaml.find("trusted: false"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("frames_outside_trained_range: 6"), std::string::npos) << yaml;

  CalibrateOptions lenient = strict;
  lenient.trust_margin_deg = 180;
  const Calibration ok = Calibrate({station}, model, lenient, [](const std::string&) {});
  EXPECT_TRUE(ok.trusted) << ok.why_not_trusted;
  EXPECT_EQ(ok.frames_outside_trained_range, 0);
  EXPECT_EQ(ok.frames_used, 6);
  // Same frames, same average either way when every frame is left out or none is.
  EXPECT_NEAR(ok.correction.pan_deg, c.correction.pan_deg, 1e-9);

  EvalOptions o;
  o.threads = 1;
  o.trust_margin_deg = 0;
  const Report strict_report = Evaluate({station}, model, o, [](const std::string&) {});
  EXPECT_GT(strict_report.samples, 0);
  EXPECT_EQ(strict_report.untrusted_samples, strict_report.samples);
  o.trust_margin_deg = 180;
  EXPECT_EQ(Evaluate({station}, model, o, [](const std::string&) {}).untrusted_samples, 0);
  WriteReport(strict_report, (dir_ / "report").string());
  std::ifstream j(dir_ / "report/report.json");
  EXPECT_EQ(nlohmann::json::parse(j)["untrusted_samples"], strict_report.samples);
  // The share and the margin in report.md's sentence (they were once printed in each other's
  // place).
  const std::string md = ReadWholeFile((dir_ / "report/report.md").string());
  const std::string n = std::to_string(strict_report.samples);
  EXPECT_NE(md.find(n + " of " + n +
                    " samples (100.0 %) got a correction outside the model's "
                    "trained decalibration range (+ 0.0 deg)"),
            std::string::npos)
      << md;
}

TEST_F(EvalTest, ThresholdsListEveryWorseMetric) {
  Report r;
  r.stages[EvalStage::kFine] = Summarise({E(0.3, 0.4, 1.6, 1.8)});
  r.stages[EvalStage::kCoarse] = Summarise({E(0.5, 0.9, 2.4, 2.9)});
  const fs::path t = dir_ / "thresholds.yaml";
  std::ofstream(t) << "fine: {tilt: 0.5, pan: 0.5, roll: 1.5, total: 2.0}\ncoarse: {total: 3.0}\n";
  EXPECT_EQ(CheckThresholds(r, t.string()),
            (std::vector<std::string>{"fine.roll 1.600 > 1.500 deg"}));
  std::ofstream(t, std::ios::trunc) << "fine: {roll: 2.0}\n";
  EXPECT_TRUE(CheckThresholds(r, t.string()).empty());
  std::ofstream(t, std::ios::trunc) << "fine: {rol: 2.0}\n";
  EXPECT_THROW(CheckThresholds(r, t.string()), Error);
}

void WriteJson(const fs::path& folder, const nlohmann::json& j) {
  fs::create_directories(folder);
  std::ofstream(folder / "report.json") << j.dump(2);
}

nlohmann::json ConstructedReport(double initial_total, double fine_total) {
  auto axes = [](double t, double p, double r, double total) {
    return nlohmann::json{{"tilt", t}, {"pan", p}, {"roll", r}, {"total", total}};
  };
  return {{"protocol", "random"},
          {"dataset", "T1"},
          {"model", "m"},
          {"samples", 400},
          {"stages",
           {{"initial", axes(3.1, 4.12, 2.49, initial_total)},
            {"coarse", axes(2.0, 2.5, 2.4, 4.5)},
            {"fine", axes(1.25, 1.5, 2.25, fine_total)}}}};
}

TEST_F(EvalTest, CompareTablesEveryReportWithItsShareOfTheInitialError) {
  WriteJson(dir_ / "reports/a", ConstructedReport(6.4, 3.2));
  nlohmann::json b = ConstructedReport(8.0, 6.0);
  b["protocol"] = "temporal";
  b["temporal"] = {{{"window", 1}, {"fine", {{"total", 6.0}}}},
                   {{"window", 10}, {"fine", {{"total", 2.5}}}}};
  WriteJson(dir_ / "reports/b", b);
  std::ofstream(dir_ / "reports/a/histograms.png") << "png";
  CompareOptions o;
  o.relative_to = dir_.string();
  const std::string md = CompareReports({{"T1 random", (dir_ / "reports/a").string()},
                                         {"T2 temporal", (dir_ / "reports/b").string()}},
                                        o);
  EXPECT_NE(md.find("| [T1 random](reports/a/report.md) | random | 400 | 3.10 / 4.12 / 2.49 / "
                    "**6.40** | 2.00 / 2.50 / 2.40 / **4.50** | 1.25 / 1.50 / 2.25 / **3.20** | "
                    "50 % |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 75 % |"), std::string::npos) << md;  // 6.0 of 8.0
  EXPECT_NE(md.find("1: 6.00 deg, 10: 2.50 deg"), std::string::npos) << md;
  EXPECT_NE(md.find("(reports/a/histograms.png)"), std::string::npos) << md;
  EXPECT_EQ(md.find("reports/b/histograms.png"), std::string::npos) << md;  // not there
}

TEST_F(EvalTest, CompareNamesTheReportAndFieldThatIsMissing) {
  nlohmann::json j = ConstructedReport(6.4, 3.2);
  j["stages"].erase("fine");
  WriteJson(dir_ / "bad", j);
  try {
    CompareReports({{"bad", (dir_ / "bad").string()}}, CompareOptions{});
    FAIL() << "a report without stages.fine was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad/report.json: stages: no field 'fine'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(CompareReports({{"none", (dir_ / "none").string()}}, CompareOptions{}), Error);
  fs::create_directories(dir_ / "garbled");
  std::ofstream(dir_ / "garbled/report.json") << "{\"protocol\": ";
  EXPECT_THROW(CompareReports({{"garbled", (dir_ / "garbled").string()}}, CompareOptions{}), Error);
}

// radcam score's built-in cascade: each case's answer is what `calibrate` gives on the case's
// own folder (its frames with the decalibrated extrinsic), scored against the truth the case
// never saw; a whole station per case (frames_per_case 0).
TEST_F(EvalTest, ScoreRunsRadcamsCascadeOnTheCaseFolders) {
  const std::string model = TinyModel();
  Suite suite;
  suite.name = "tiny";
  SuiteSet set;
  set.name = "station";
  set.dataset = MakeDataset("station", 5, 7);
  suite.sets = {set};
  suite.cases_per_set = 2;
  suite.frames_per_case = 0;
  ScoreOptions o;
  o.calibrator = "builtin:radcam:" + model;
  o.out = (dir_ / "score").string();
  o.threads = 1;
  const ScoreReport r = Score(
      suite, o, [](const SuiteSet& s) { return s.dataset; }, [](const std::string&) {});
  ASSERT_EQ(r.cases.size(), 2u);
  const Dataset source = Dataset::Open(set.dataset);
  const Eigen::Matrix3d truth =
      source.rig(source.frames()[0].rig_id).T_camera_radar.topLeftCorner<3, 3>();
  for (const CaseResult& c : r.cases) {
    ASSERT_TRUE(c.ok) << c.id << ": " << c.failure;
    EXPECT_EQ(c.frames, 5);
    const std::string folder = o.out + "/cases/station/" + c.id;
    CalibrateOptions same;
    same.threads = o.threads;  // torch's sums in another order on other threads
    const Calibration again = Calibrate({folder + "/data"}, model, same, [](const std::string&) {});
    EXPECT_NEAR(c.error.total_deg, RotationErrorDeg(again.T_camera_radar.linear(), truth).total_deg,
                1e-6);
    EXPECT_GT(std::abs(c.error.total_deg - c.initial.total_deg), 1e-6) << "no correction";
  }
  EXPECT_THROW(Score(
                   suite,
                   [&] {
                     ScoreOptions b = o;
                     b.calibrator = "builtin:radcam:";
                     return b;
                   }(),
                   [](const SuiteSet& s) { return s.dataset; }, [](const std::string&) {}),
               Error);
}

}  // namespace
}  // namespace radcam::eval
