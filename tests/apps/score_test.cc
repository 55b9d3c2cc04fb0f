// radcam score end to end (docs/score.md): the suite's cases written, real calibrator processes
// run on them, their answers read in every form and scored against the truth, their failures
// named, the run resumed, and the reports, the JUnit file (against an independent schema) and
// the exit codes.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../testing/process.h"
#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/dataset.h"
#include "radcam/core/file.h"
#include "radcam/core/rigid.h"
#include "radcam/formats/extrinsic_file.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

class ScoreTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    test::MakeTinyDataset(dir_ / "station", 6, 40, 3);
    const Dataset d = Dataset::Open((dir_ / "station").string());
    truth_ = ToRigidTransform(d.rig(d.frames()[0].rig_id).T_camera_radar, "truth");
    camera_ = d.rig(d.frames()[0].rig_id).camera.Model();
  }
  // A suite of one set (the tiny station, on disk), `cases` cases of one frame, `extra` YAML.
  std::string WriteSuite(int cases, const std::string& extra = "") {
    const std::string path = (dir_ / "suite.yaml").string();
    std::ofstream(path) << "name: tiny\nsets:\n  - {name: station, dataset: station}\n"
                        << "cases_per_set: " << cases << "\nframes_per_case: 1\n"
                        << "time_limit_s: 2\n"
                        << extra;
    return path;
  }
  // A calibrator script: `body` runs with $1 the case folder and $2 the answer's path.
  std::string Script(const std::string& name, const std::string& body) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << "#!/bin/sh\nset -e\n" << body << "\n";
    fs::permissions(path, fs::perms::owner_all);
    return path;
  }
  int Score(const std::string& suite, const std::string& calibrator, const std::string& out,
            std::string* output) {
    return test::Shell(std::string(RADCAM_BINARY) + " score --suite '" + suite +
                           "' --calibrator '" + calibrator + "' --out '" + out + "' --jobs 2",
                       output);
  }
  nlohmann::json Report(const std::string& out) {
    return nlohmann::json::parse(ReadWholeFile(out + "/report.json"));
  }

  Eigen::Isometry3d truth_;
  CameraModel camera_;
};

// A calibrator that knows the answer (the truth, written here in all four forms, one per case)
// scores zero in every form; the case folder holds the frames with the decalibrated extrinsic,
// never the truth; identity scores exactly the initial error.
TEST_F(ScoreTest, TheTruthInAnyFormScoresZeroAndIdentityTheInitialError) {
  for (const auto& [form, file] : {std::pair{ExtrinsicFormat::kRadcam, "truth.yaml"},
                                   {ExtrinsicFormat::kOpenCv, "truth.cv.yaml"},
                                   {ExtrinsicFormat::kKitti, "truth.txt"},
                                   {ExtrinsicFormat::kRos, "truth.ros.yaml"}}) {
    WriteFileAtomically((dir_ / file).string(), FormatExtrinsic(truth_, form, &camera_));
  }
  // The case number picks the form: a-000 radcam, 001 opencv, 002 kitti, 003 ros.
  const std::string oracle =
      Script("oracle.sh",
             "case $1 in *000) f=truth.yaml;; *001) f=truth.cv.yaml;; *002) f=truth.txt;; "
             "*) f=truth.ros.yaml;; esac\ncp \"" +
                 dir_.string() + "/$f\" \"$2\"");
  const std::string suite = WriteSuite(4, "thresholds: {median_total_deg: 0.01}\n");
  std::string output;
  ASSERT_EQ(Score(suite, oracle, (dir_ / "oracle").string(), &output), 0) << output;
  const nlohmann::json oracle_report = Report((dir_ / "oracle").string());
  ASSERT_EQ(oracle_report["cases"].size(), 4u);
  for (const auto& c : oracle_report["cases"]) {
    EXPECT_TRUE(c["ok"].get<bool>()) << c.dump();
    EXPECT_LT(c["error"]["total_deg"].get<double>(), 1e-5) << c.dump();
    EXPECT_LT(c["translation_error_m"].get<double>(), 1e-5) << c.dump();
    EXPECT_GT(c["initial"]["total_deg"].get<double>(), 0.5) << c.dump();
  }
  // The case's data carries the decalibrated extrinsic, as initial.yaml does.
  const std::string case0 = (dir_ / "oracle/cases/station/station-000").string();
  const Eigen::Isometry3d initial =
      ParseExtrinsicFile(ReadWholeFile(case0 + "/initial.yaml"), "initial.yaml");
  const Dataset data = Dataset::Open(case0 + "/data");
  EXPECT_TRUE(data.rig(data.frames()[0].rig_id).T_camera_radar.isApprox(initial.matrix(), 1e-12));
  EXPECT_FALSE(initial.matrix().isApprox(truth_.matrix(), 1e-3));
  EXPECT_EQ(data.frames().size(), 1u);
  // ... and so does the case's KITTI radar layout (the suite's default exports).
  const Eigen::Isometry3d kitti =
      ParseExtrinsicAnyForm(ReadWholeFile(case0 + "/kitti-radar/calib/000000.txt"), "kitti calib");
  EXPECT_TRUE(kitti.matrix().isApprox(initial.matrix(), 1e-9));

  ASSERT_EQ(Score(suite, "builtin:identity", (dir_ / "identity").string(), &output), 1) << output;
  const nlohmann::json identity = Report((dir_ / "identity").string());
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(identity["cases"][i]["error"]["total_deg"].get<double>(),
                identity["cases"][i]["initial"]["total_deg"].get<double>(), 1e-9);
    // The same suite and seed: the same decalibrations as the oracle's run.
    EXPECT_EQ(identity["cases"][i]["decalibration_deg"],
              oracle_report["cases"][i]["decalibration_deg"]);
  }
  EXPECT_NE(output.find("THRESHOLD FAILED"), std::string::npos) << output;

  // The leaderboard ranks them: the oracle first; its picture is written beside the table.
  const std::string board = (dir_ / "board/leaderboard.md").string();
  // A label may hold '=' (the folder follows the last one).
  ASSERT_EQ(test::Shell(std::string(RADCAM_BINARY) + " compare --score 'identity (R = I)=" +
                            (dir_ / "identity").string() + "' --score oracle='" +
                            (dir_ / "oracle").string() + "' --out '" + board + "'",
                        &output),
            0)
      << output;
  const std::string md = ReadWholeFile(board);
  EXPECT_NE(md.find("| 1 | oracle | 0.00 / 0.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | identity (R = I) |"), std::string::npos) << md;
  EXPECT_TRUE(fs::file_size(dir_ / "board/leaderboard.png") > 1000);
}

// Calibrators that crash, hang past the limit, answer garbage, answer a matrix that is no
// rotation or write nothing are each scored as failures, named, with their stderr kept; the run
// goes on; the JUnit file passes the Apache Ant JUnit schema (tests/data/JUnit.xsd).
TEST_F(ScoreTest, FailingCalibratorsAreNamedAndTheRunGoesOn) {
  const std::string bad = Script(
      "bad.sh",
      "case $1 in\n"
      "  *000) echo 'segfault in my solver' >&2; exit 3;;\n"
      "  *001) sleep 30;;\n"
      "  *002) echo 'hello' > \"$2\";;\n"
      "  *003) printf 'T_camera_radar:\\n  - [2, 0, 0, 0]\\n  - [0, 2, 0, 0]\\n  - [0, 0, 2, 0]\\n"
      "  - [0, 0, 0, 1]\\n' > \"$2\";;\n"
      "  *004) true;;\n"
      "  *) cp \"$1/initial.opencv.yaml\" \"$2\";;\n"
      "esac");
  const std::string suite = WriteSuite(6);
  std::string output;
  const std::string out = (dir_ / "bad").string();
  EXPECT_EQ(Score(suite, bad, out, &output), 1) << output;
  const nlohmann::json r = Report(out);
  ASSERT_EQ(r["cases"].size(), 6u);
  auto failure = [&](int i) { return r["cases"][i]["failure"].get<std::string>(); };
  EXPECT_EQ(failure(0), "crashed (exit 3)");
  EXPECT_NE(r["cases"][0]["stderr_tail"].get<std::string>().find("segfault in my solver"),
            std::string::npos);
  EXPECT_EQ(failure(1), "timed out after 2 s");
  EXPECT_NE(failure(2).find("bad answer"), std::string::npos) << failure(2);
  EXPECT_NE(failure(3).find("bad answer"), std::string::npos) << failure(3);
  EXPECT_NE(failure(3).find("T_camera_radar"), std::string::npos) << failure(3);
  EXPECT_EQ(failure(4), "wrote no answer");
  EXPECT_TRUE(r["cases"][5]["ok"].get<bool>()) << r["cases"][5].dump();
  EXPECT_EQ(r["sets"][0]["failures"].get<int>(), 5);
  const std::string md = ReadWholeFile(out + "/report.md");
  EXPECT_NE(md.find("`station-001`: timed out after 2 s"), std::string::npos) << md;

  std::string xml;
  const int valid = test::Shell(
      "xmllint --noout --schema '" + std::string(JUNIT_SCHEMA) + "' '" + out + "/junit.xml'", &xml);
  EXPECT_EQ(valid, 0) << xml;
  const std::string junit = ReadWholeFile(out + "/junit.xml");
  EXPECT_NE(junit.find("failures=\"6\""), std::string::npos) << junit;  // 5 cases + thresholds
  EXPECT_NE(junit.find("segfault in my solver"), std::string::npos);
}

// A second run reads the finished cases back instead of running them again; a suite file with
// an unknown key, or an unknown built-in calibrator, is refused naming the file, line and key.
TEST_F(ScoreTest, ARunResumesAndBadInputIsNamed) {
  const std::string count = (dir_ / "calls.txt").string();
  const std::string once =
      Script("once.sh", "echo x >> '" + count + "'\ncp \"$1/initial.yaml\" \"$2\"");
  const std::string suite = WriteSuite(3);
  std::string output;
  const std::string out = (dir_ / "resume").string();
  ASSERT_EQ(Score(suite, once, out, &output), 0) << output;  // no thresholds: passes
  EXPECT_EQ(ReadWholeFile(count), "x\nx\nx\n");
  fs::remove(out + "/cases/station/station-001/result.json");
  Score(suite, once, out, &output);
  EXPECT_EQ(ReadWholeFile(count), "x\nx\nx\nx\n") << output;

  std::ofstream(dir_ / "typo.yaml") << "name: typo\nsets:\n  - {name: a, dataset: station}\n"
                                    << "cases_per_sett: 3\n";
  EXPECT_EQ(Score((dir_ / "typo.yaml").string(), "builtin:identity", out + "2", &output), 1);
  EXPECT_NE(output.find("typo.yaml:4"), std::string::npos) << output;
  EXPECT_NE(output.find("cases_per_sett"), std::string::npos) << output;
  EXPECT_EQ(Score(suite, "builtin:magic", out + "3", &output), 1);
  EXPECT_NE(output.find("builtin:identity, builtin:radcam:MODEL"), std::string::npos) << output;
}

// A drive (a rig on a car, every frame with its own extrinsic) is scored on its frames' own
// extrinsics: each case's frames carry them turned by one decalibration, and the answer is the
// case's first frame's. An oracle that answers each case's first source frame's truth scores
// zero, identity the initial error, and the refinement (fixed stations only) is refused.
TEST_F(ScoreTest, ADriveIsScoredOnItsFramesOwnExtrinsics) {
  std::string output;
  ASSERT_EQ(
      test::Shell(std::string(RADCAM_BINARY) + " generate --scenario ego-nuscenes --out '" +
                      (dir_ / "drive").string() + "' --frames 8 --seed 5 --set sampling.episodes=1",
                  &output),
      0)
      << output;
  const Dataset drive = Dataset::Open((dir_ / "drive").string());
  ASSERT_TRUE(drive.info().moving_rig);
  for (const FrameEntry& f : drive.frames()) {
    const RigRecord& rig = drive.rig(f.rig_id);
    WriteFileAtomically(
        (dir_ / ("truth-" + f.id + ".yaml")).string(),
        FormatExtrinsic(ToRigidTransform(rig.T_camera_radar, "truth"), ExtrinsicFormat::kRadcam));
  }
  const std::string oracle =
      Script("drive-oracle.sh", "id=$(awk -F, 'NR == 2 {print $1}' \"$1/data/frames.csv\")\ncp \"" +
                                    dir_.string() + "/truth-$id.yaml\" \"$2\"");
  const std::string suite = (dir_ / "drive.yaml").string();
  std::ofstream(suite) << "name: drive\nsets:\n  - {name: car, dataset: drive}\n"
                       << "cases_per_set: 2\nframes_per_case: 3\ntime_limit_s: 10\n";
  ASSERT_EQ(Score(suite, oracle, (dir_ / "drive-oracle").string(), &output), 0) << output;
  const nlohmann::json r = Report((dir_ / "drive-oracle").string());
  ASSERT_EQ(r["cases"].size(), 2u);
  for (const auto& c : r["cases"]) {
    ASSERT_TRUE(c["ok"].get<bool>()) << c.dump();
    EXPECT_LT(c["error"]["total_deg"].get<double>(), 1e-5) << c.dump();
    EXPECT_LT(c["translation_error_m"].get<double>(), 1e-6) << c.dump();
    EXPECT_GT(c["initial"]["total_deg"].get<double>(), 0.5) << c.dump();
  }
  // Case 1's frames (source frames 4-6): each its own extrinsic, all turned alike, and the
  // initial extrinsic is its first frame's.
  const std::string case1 = (dir_ / "drive-oracle/cases/car/car-001").string();
  const Dataset data = Dataset::Open(case1 + "/data");
  ASSERT_EQ(data.frames().size(), 3u);
  EXPECT_TRUE(data.info().moving_rig);
  const Eigen::Isometry3d initial =
      ParseExtrinsicFile(ReadWholeFile(case1 + "/initial.yaml"), "initial.yaml");
  const auto own = [&](const Dataset& d, std::size_t i) {
    return ToRigidTransform(d.rig(d.frames()[i].rig_id).T_camera_radar, "T_camera_radar");
  };
  const Eigen::Isometry3d turn = initial * own(drive, 4).inverse();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(data.frames()[i].id, drive.frames()[4 + i].id);
    EXPECT_TRUE(
        (own(data, i) * own(drive, 4 + i).inverse()).matrix().isApprox(turn.matrix(), 1e-9));
  }
  EXPECT_NE(ReadWholeFile(case1 + "/case.yaml").find("drive: true"), std::string::npos);

  ASSERT_EQ(Score(suite, "builtin:identity", (dir_ / "drive-identity").string(), &output), 0);
  const nlohmann::json identity = Report((dir_ / "drive-identity").string());
  for (const auto& c : identity["cases"]) {
    EXPECT_NEAR(c["error"]["total_deg"].get<double>(), c["initial"]["total_deg"].get<double>(),
                1e-9);
  }
  // The same drive as a recording, through nuScenes' tables: its frames are named by tokens, and
  // time alone says which belong to one drive.
  ASSERT_EQ(test::Shell(std::string(RADCAM_BINARY) + " export '" + (dir_ / "drive").string() +
                            "' --to nuscenes --out '" + (dir_ / "drive-nuscenes").string() +
                            "' && " + RADCAM_BINARY + " import --from nuscenes '" +
                            (dir_ / "drive-nuscenes").string() + "' --out '" +
                            (dir_ / "drive-recorded").string() + "'",
                        &output),
            0)
      << output;
  std::ofstream(dir_ / "recorded.yaml")
      << "name: recorded\nsets:\n  - {name: car, dataset: drive-recorded}\n"
      << "cases_per_set: 2\nframes_per_case: 3\nexports: []\n";
  ASSERT_EQ(Score((dir_ / "recorded.yaml").string(), "builtin:identity",
                  (dir_ / "recorded-identity").string(), &output),
            0)
      << output;
  const nlohmann::json recorded = Report((dir_ / "recorded-identity").string());
  ASSERT_EQ(recorded["cases"].size(), 2u);
  for (const auto& c : recorded["cases"]) EXPECT_EQ(c["frames"].get<int>(), 3) << c.dump();

  Score(suite, "builtin:radcam-refine:ego-nuscenes", (dir_ / "drive-refine").string(), &output);
  const std::string refused = Report((dir_ / "drive-refine").string())["cases"][0]["failure"];
  EXPECT_NE(refused.find("refused"), std::string::npos) << refused;
  EXPECT_NE(refused.find("fixed station"), std::string::npos) << refused;
}

// The refinement alone (builtin:refine:MODEL: from the given extrinsic; the model's cascade runs
// but its answer is not used) over whole stations decalibrated within its reach (1 / 1 / 0.5
// deg): every case answered, well inside its initial error, and not the cascade's answer.
TEST_F(ScoreTest, TheRefinementAloneIsABuiltInCalibrator) {
  std::ofstream(dir_ / "near.yaml")
      << "name: near\nsets:\n  - {name: a9, scenario: a9-gantry, seed: 7, episodes: 1, "
         "frames: 40,\n     set: [sampling.image_width_px=240, sampling.image_height_px=150, "
         "traffic.warmup_s=60]}\ncases_per_set: 2\nframes_per_case: 0\nseed: 3\n"
         "tilt_deg: 1\npan_deg: 1\nroll_deg: 0.5\ntranslation_m: 0\nexports: []\n";
  const std::string suite = (dir_ / "near.yaml").string();
  std::string output;
  Score(suite, "builtin:refine:a9-gantry", (dir_ / "alone").string(), &output);
  Score(suite, "builtin:radcam:a9-gantry", (dir_ / "cascade").string(), &output);
  const nlohmann::json alone = Report((dir_ / "alone").string());
  const nlohmann::json cascade = Report((dir_ / "cascade").string());
  ASSERT_EQ(alone["cases"].size(), 2u) << output;
  ASSERT_EQ(cascade["cases"].size(), 2u) << output;
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& c = alone["cases"][i];
    ASSERT_TRUE(c["ok"].get<bool>()) << c.dump();
    EXPECT_LT(c["error"]["total_deg"].get<double>(), 0.5 * c["initial"]["total_deg"].get<double>())
        << c.dump();
    EXPECT_NE(c["error"]["total_deg"].get<double>(),
              cascade["cases"][i]["error"]["total_deg"].get<double>());
  }
}

// The example calibrator of examples/ (Python, edge alignment, nothing of radcam's code) run
// from the outside on the quick suite's real frames of the default station: every case
// answered, each closer to the truth than half its initial error.
TEST_F(ScoreTest, TheExampleCalibratorFromOutsideIsScored) {
  const std::string out = (dir_ / "example").string();
  std::string output;
  ASSERT_EQ(Score("quick", std::string("/usr/bin/python3 ") + EXAMPLE_CALIBRATOR, out, &output), 0)
      << output;
  const nlohmann::json r = Report(out);
  ASSERT_EQ(r["cases"].size(), 2u);
  for (const auto& c : r["cases"]) {
    ASSERT_TRUE(c["ok"].get<bool>()) << c.dump();
    EXPECT_LT(c["error"]["total_deg"].get<double>(), 0.5 * c["initial"]["total_deg"].get<double>())
        << c.dump();
  }
}

}  // namespace
}  // namespace radcam
