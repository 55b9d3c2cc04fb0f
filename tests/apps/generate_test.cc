// radcam generate end to end, through the real binary: SUMO, OSMesa and the radar model.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "../testing/eigen.h"
#include "../testing/temp_dir.h"
#include "radcam/core/csv.h"
#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/projection.h"
#include "radcam/scenarios/scenario.h"

extern char** environ;

namespace radcam {
namespace {

namespace fs = std::filesystem;

class GenerateTest : public test::TempDirTest {
 protected:
  // Small and quick: the default scenario at 240x150 with a short warm-up.
  static std::vector<std::string> Args(const std::string& out, int frames) {
    return {"generate",
            "--scenario",
            "a9-gantry",
            "--out",
            out,
            "--frames",
            std::to_string(frames),
            "--set",
            "sampling.image_width_px=240",
            "--set",
            "sampling.image_height_px=150",
            "--set",
            "traffic.warmup_s=60"};
  }
  static int Run(std::vector<std::string> args, const std::string& env = "",
                 std::string* output = nullptr) {
    std::string command = env + " " RADCAM_BINARY;
    for (const auto& a : args) command += " '" + a + "'";
    const fs::path log = fs::temp_directory_path() / ("radcam_run_" + std::to_string(::getpid()));
    command += " > '" + (output ? log.string() : std::string("/dev/null")) + "' 2>&1";
    const int status = std::system(command.c_str());
    if (output) {
      *output = Bytes(log);
      fs::remove(log);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Starts radcam with `args` in the background, output discarded.
  static pid_t Spawn(std::vector<std::string> args) {
    args.insert(args.begin(), RADCAM_BINARY);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, RADCAM_BINARY, &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    return pid;
  }
  // Waits (at most 2 minutes) until `file` holds `text`.
  static bool WaitFor(const fs::path& file, const std::string& text) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      if (Bytes(file).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  static std::string Bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  // Every file of two datasets, byte for byte.
  static void ExpectSameFiles(const fs::path& a, const fs::path& b) {
    std::map<std::string, std::string> fa, fb;
    for (const auto& [root, files] : {std::pair{a, &fa}, std::pair{b, &fb}}) {
      for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.is_regular_file()) (*files)[fs::relative(e.path(), root).string()] = Bytes(e.path());
      }
    }
    ASSERT_EQ(fa.size(), fb.size());
    for (const auto& [name, bytes] : fa) {
      ASSERT_TRUE(fb.count(name)) << name;
      EXPECT_TRUE(fb[name] == bytes) << name << " differs";
    }
  }
  // Starts radcam with `args`, sends `signal` once frames.csv lists `frames` frames, and returns
  // the wait status.
  static int SignalAfterFrames(std::vector<std::string> args, const fs::path& out, int frames,
                               int signal) {
    return SignalAfterRows(std::move(args), out / "frames.csv", frames, signal);
  }
  // The same for any CSV file that grows by rows below a header line.
  static int SignalAfterRows(std::vector<std::string> args, const fs::path& csv, int rows,
                             int signal) {
    const pid_t pid = Spawn(std::move(args));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string text = Bytes(csv);
      if (std::count(text.begin(), text.end(), '\n') >= rows + 1) break;  // + header
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
  }
};

// The paper's sampler keeps a decalibration only when >= 10 detections stay in the image; the
// built-in stations must give enough detections for most frames to pass it (docs/scenario.md:
// at 2,600 veh/h and a 200 m radar they gave 9.7 per scan and 37 % of the draws survived).
TEST_F(GenerateTest, BuiltInStationsGiveThePapersDetectionDensity) {
  for (const char* scenario : {"a9-gantry", "a9-gantry-b"}) {
    SCOPED_TRACE(scenario);
    const fs::path out = dir_ / scenario;
    ASSERT_EQ(
        Run({"generate", "--scenario", scenario, "--out", out.string(), "--frames", "20", "--set",
             "sampling.image_width_px=240", "--set", "sampling.image_height_px=150"}),
        0);
    const Dataset d = Dataset::Open(out.string());
    const RigRecord& rig = d.rig(0);
    const CameraModel camera = rig.camera.Model();
    const Eigen::Isometry3d H(rig.T_camera_radar);
    int detections = 0, frames_with_ten_in_image = 0;
    for (const FrameEntry& f : d.frames()) {
      int in_image = 0;
      for (const RadarRecord& r : d.ReadRadar(f)) {
        ++detections;
        in_image += ProjectPoint(camera, H, r.position_m).in_image;
      }
      frames_with_ten_in_image += in_image >= 10;
    }
    const double frames = static_cast<double>(d.frames().size());
    EXPECT_GE(detections / frames, 18.0);  // measured: ~27 per scan on both stations
    EXPECT_GE(frames_with_ten_in_image / frames, 0.8);
  }
}

// The paper's inputs were 1920x1200 camera frames scaled down, i.e. filtered. A supersampled
// 240x150 image must be much closer to that (rendered at full size, INTER_AREA) than one sample
// per pixel, whose far cars and lane markings alias (measured: 7.8 against 2.2 grey levels RMS).
TEST_F(GenerateTest, SupersampledImagesLookLikeACameraFrameScaledDown) {
  auto image = [&](const std::string& name, int w, int h, int supersampling) {
    const fs::path out = dir_ / name;
    EXPECT_EQ(Run({"generate", "--scenario", "a9-gantry", "--out", out.string(), "--frames", "1",
                   "--seed", "7", "--set", "environment.noise_sigma=0", "--set",
                   "sampling.image_width_px=" + std::to_string(w), "--set",
                   "sampling.image_height_px=" + std::to_string(h), "--set",
                   "sampling.supersampling=" + std::to_string(supersampling)}),
              0);
    const Dataset d = Dataset::Open(out.string());
    return d.ReadImage(d.frames().front());
  };
  const cv::Mat full = image("full", 1920, 1200, 1);
  cv::Mat reference;
  cv::resize(full, reference, cv::Size(240, 150), 0, 0, cv::INTER_AREA);
  auto rms = [&](const cv::Mat& m) {
    cv::Mat d;
    cv::absdiff(m, reference, d);
    d.convertTo(d, CV_64F);
    return std::sqrt(cv::mean(d.mul(d))[0]);
  };
  const double aliased = rms(image("ss1", 240, 150, 1));
  const double filtered = rms(image("ss3", 240, 150, 3));
  EXPECT_LT(filtered, 0.5 * aliased) << "ss1 " << aliased << ", ss3 " << filtered;
  EXPECT_LT(filtered, 4.0);
  // The built-in stations store supersampled images by default.
  EXPECT_EQ(ScenarioFile::Open("a9-gantry").Episode(0).sampling.supersampling, 3);
}

// Two generate runs on one folder (a mis-set array index, a restarted pod whose predecessor still
// runs) once both exited 0 and left 60 rows for 30 frames. The second must fail at once naming
// the folder and the holder, and the first must finish a complete dataset.
TEST_F(GenerateTest, SecondWriterOfAFolderFailsAtOnceNamingTheHolder) {
  const fs::path out = dir_ / "data";
  const pid_t first = Spawn(Args(out.string(), 30));
  ASSERT_TRUE(WaitFor(out / ".radcam.lock", "pid " + std::to_string(first) + " on "));
  std::string output;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(Run(Args(out.string(), 30), "", &output), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20)) << "not at once";
  EXPECT_NE(output.find(out.string() + " is being written by another process: pid " +
                        std::to_string(first) + " on "),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("(radcam generate, since "), std::string::npos) << output;
  int status = 0;
  ASSERT_EQ(::waitpid(first, &status, 0), first);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const Dataset d = Dataset::Open(out.string());
  EXPECT_EQ(d.frames().size(), 30u);
  const std::string csv = Bytes(out / "frames.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 31);  // header + 30 rows, no duplicates
  EXPECT_FALSE(fs::exists(out / ".radcam.lock"));           // removed by its holder at the end
}

// The same for a model folder; a trainer killed with SIGKILL leaves its lock file behind, but
// the kernel released the lock, so the resume is not blocked.
TEST_F(GenerateTest, SecondTrainerOfAModelFolderFailsAndAKilledOneNeverBlocks) {
  const fs::path data = dir_ / "data", model = dir_ / "model";
  ASSERT_EQ(Run(Args(data.string(), 12)), 0);
  const std::vector<std::string> train = {
      "train",   "--data", data.string(), "--val", data.string(), "--out", model.string(),
      "--stage", "coarse", "--epochs",    "30",    "--threads",   "1"};
  const pid_t first = Spawn(train);
  ASSERT_TRUE(WaitFor(model / ".radcam.lock", "pid " + std::to_string(first) + " on "));
  std::string output;
  EXPECT_EQ(Run(train, "", &output), 1);
  EXPECT_NE(output.find(model.string() + " is being written by another process: pid " +
                        std::to_string(first) + " on "),
            std::string::npos)
      << output;
  ASSERT_TRUE(WaitFor(model / "coarse" / "log.csv", "\n1,"));  // one epoch done
  ::kill(first, SIGKILL);
  int status = 0;
  ::waitpid(first, &status, 0);
  ASSERT_TRUE(fs::exists(model / ".radcam.lock"));  // left behind by the killed process
  std::vector<std::string> resume = train;
  resume[resume.size() - 3] = "2";  // --epochs 2
  resume.push_back("--resume");
  EXPECT_EQ(Run(resume, "", &output), 0) << output;
  EXPECT_TRUE(fs::exists(model / "coarse.pt"));
}

TEST_F(GenerateTest, DefaultScenarioGivesAConsistentDataset) {
  const fs::path out = dir_ / "data";
  ASSERT_EQ(Run(Args(out.string(), 8)), 0);
  const Dataset d = Dataset::Open(out.string());  // checks that every listed file exists
  ASSERT_EQ(d.frames().size(), 8u);
  EXPECT_EQ(d.info().source, DatasetSource::kSynthetic);

  // The rig's extrinsic is the one the scenario implies.
  ScenarioFile file = ScenarioFile::Open("a9-gantry");
  const Scenario s = file.Episode(0);
  const RigRecord& rig = d.rig(0);
  EXPECT_TRUE(test::MatricesNear(rig.T_camera_radar, s.T_camera_radar().matrix(), 1e-12));
  EXPECT_EQ(rig.camera.width_px, 240);
  EXPECT_NEAR(rig.camera.fx_px, 4266.2 / 8, 0.1);

  const CameraModel camera = rig.camera.Model();
  const Eigen::Isometry3d H(rig.T_camera_radar);
  int linked = 0, inside = 0, clutter = 0;
  for (const FrameEntry& f : d.frames()) {
    EXPECT_EQ(d.ReadImage(f).cols, 240);
    const auto radar = d.ReadRadar(f);
    const FrameTruth truth = d.ReadTruth(f);
    ASSERT_EQ(truth.detection_vehicle.size(), radar.size());
    std::map<std::uint32_t, TruthVehicle> by_id;
    for (const TruthVehicle& v : truth.vehicles) by_id[v.id] = v;
    for (std::size_t i = 0; i < radar.size(); ++i) {
      const std::uint32_t vid = truth.detection_vehicle[i];
      if (vid == 0) {
        ++clutter;
        continue;
      }
      ASSERT_TRUE(by_id.count(vid)) << "detection of unknown vehicle " << vid;
      const TruthVehicle& v = by_id[vid];
      const Projection p = ProjectPoint(camera, H, radar[i].position_m);
      if (!p.in_image || v.box_u0 < 0) continue;
      ++linked;
      // Within the box, or within the radar's noise (0.25 m, 0.3 deg: ~1 px here) of it.
      const double margin = 2.0;
      const bool in = p.uv.x() >= v.box_u0 - margin && p.uv.x() < v.box_u1 + margin &&
                      p.uv.y() >= v.box_v0 - margin && p.uv.y() < v.box_v1 + margin;
      inside += in;
      if (!in && std::getenv("RADCAM_DEBUG_TEST")) {
        std::cout << f.id << " vehicle " << vid << " " << ToString(v.vehicle_class) << " vis "
                  << v.visible_fraction << " box [" << v.box_u0 << "," << v.box_v0 << ","
                  << v.box_u1 << "," << v.box_v1 << ") uv " << p.uv.transpose() << " range "
                  << radar[i].position_m.norm() << "\n";
      }
    }
  }
  std::cout << inside << " of " << linked << " detections of visible vehicles lie in their box; "
            << clutter << " clutter\n";
  EXPECT_GT(linked, 30);
  EXPECT_GT(inside, 0.8 * linked) << inside << " of " << linked;
  EXPECT_GT(clutter, 0);
}

// Golden output of the whole generator: dataset.yaml, frames.csv and every frame's detections and
// ground truth (boxes from the renderer's instance buffer included; images left out) of a short
// a9-gantry run, hashed. A change that moves any of them must be deliberate and come with a new
// generator version (kGeneratorVersion); then update these values. Tied to this platform (Debian
// 12's SUMO, Mesa and libm on x86-64).
TEST_F(GenerateTest, GoldenDatasetOfTheDefaultScenario) {
  const fs::path out = dir_ / "data";
  std::vector<std::string> args = Args(out.string(), 3);
  args.insert(args.end(), {"--seed", "5"});
  ASSERT_EQ(Run(args), 0);
  const Dataset d = Dataset::Open(out.string());
  std::string radar, truth;
  for (const FrameEntry& f : d.frames()) {
    radar += Bytes(out / f.radar);
    truth += Bytes(out / f.truth);
  }
  // dataset.yaml changed on 2026-12-21 with the scenario's new keys (ego, radar zero_z,
  // parked_per_km) in the rig's resolved scenario, and on 2026-12-22 with roadside: (none by
  // default) and road.drive_left, and again with the radar's scans: (none by default); frames,
  // radar and truth did not, so the generator version stayed. Generator version 3 (2026-12-22):
  // the ids from the colour pass's middle samples moved a few truth rows by an edge pixel. The
  // radar's dynamic-property keys (off by default) changed dataset.yaml only, and so did
  // environment.road_wetness (0 by default). Generator version 4 (2026-12-22): the ground shaded
  // per pixel changed the images only (and dataset.yaml's version and its sampling key).
  // Generator version 5 (2026-12-25): a 2D radar's clutter stored flat; this 3D radar's data
  // did not move, dataset.yaml's version did.
  EXPECT_EQ(HashText(Bytes(out / "dataset.yaml")), 6495747568192515558ull);
  EXPECT_EQ(HashText(Bytes(out / "frames.csv")), 4519735099981045474ull);
  EXPECT_EQ(HashText(radar), 6694510004963181419ull) << radar.substr(0, 300);
  EXPECT_EQ(HashText(truth), 14919147795727353377ull) << truth.substr(0, 300);
}

TEST_F(GenerateTest, KilledRunResumesToTheSameFiles) {
  const fs::path whole = dir_ / "whole", resumed = dir_ / "resumed";
  ASSERT_EQ(Run(Args(whole.string(), 12)), 0);

  // Start the same job and kill it hard once a few frames are listed.
  SignalAfterFrames(Args(resumed.string(), 12), resumed, 4, SIGKILL);
  const std::size_t listed = Dataset::Open(resumed.string()).frames().size();
  EXPECT_GE(listed, 4u);
  EXPECT_LT(listed, 12u) << "the run finished before it was killed";

  ASSERT_EQ(Run(Args(resumed.string(), 12)), 0);
  ExpectSameFiles(whole, resumed);
}

TEST_F(GenerateTest, InterruptedBySigintStopsCleanlyAndResumes) {
  const fs::path out = dir_ / "data";
  const int status = SignalAfterFrames(Args(out.string(), 40), out, 2, SIGINT);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);  // 128 + SIGINT: stopped after a whole frame
  const std::size_t listed = Dataset::Open(out.string()).frames().size();
  EXPECT_GT(listed, 0u);
  EXPECT_LT(listed, 40u);
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  }
  ASSERT_EQ(Run(Args(out.string(), 40)), 0);
  EXPECT_EQ(Dataset::Open(out.string()).frames().size(), 40u);
}

// A full disk: a 1 MiB tmpfs holds the first dozen frames at 240x150. The run must stop with the
// file and the reason, leave a dataset whose every listed frame is whole, and resume elsewhere
// to exactly the files of an uninterrupted run.
TEST_F(GenerateTest, FullDiskIsNamedAndTheDatasetStaysConsistent) {
  const fs::path whole = dir_ / "whole", small = dir_ / "small", resumed = dir_ / "resumed";
  fs::create_directories(small);
  if (std::system(
          ("mount -t tmpfs -o size=1m tmpfs '" + small.string() + "' 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN)";
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { std::system(("umount '" + p.string() + "' 2>/dev/null").c_str()); }
  } unmount{small};
  const fs::path out = small / "data", log = dir_ / "log.txt";
  std::string command = RADCAM_BINARY;
  for (const auto& a : Args(out.string(), 40)) command += " '" + a + "'";
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string message = Bytes(log);
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
  EXPECT_NE(message.find(out.string() + "/"), std::string::npos) << message;  // names the file

  const Dataset d = Dataset::Open(out.string());
  EXPECT_GT(d.frames().size(), 0u);
  EXPECT_LT(d.frames().size(), 40u);
  for (const FrameEntry& e : d.frames()) {
    EXPECT_FALSE(d.ReadImage(e).empty()) << e.id;
    EXPECT_NO_THROW(d.ReadRadar(e)) << e.id;
    EXPECT_NO_THROW(d.ReadTruth(e)) << e.id;
  }
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();

  fs::copy(out, resumed, fs::copy_options::recursive);
  ASSERT_EQ(Run(Args(resumed.string(), 40)), 0);
  ASSERT_EQ(Run(Args(whole.string(), 40)), 0);
  ExpectSameFiles(whole, resumed);
}

// radcam train through the binary, killed hard mid-stage: the checkpoints of every completed
// epoch survive, and --resume continues from them, losing at most the epoch in progress.
using TrainCliTest = GenerateTest;

TEST_F(TrainCliTest, KilledTrainingResumesLosingAtMostTheEpochInProgress) {
  const fs::path data = dir_ / "data", model = dir_ / "model";
  ASSERT_EQ(Run(Args(data.string(), 30)), 0);
  const std::vector<std::string> train = {
      "train",   "--data", data.string(), "--val", data.string(), "--out", model.string(),
      "--stage", "coarse", "--epochs",    "8",     "--threads",   "1"};
  const fs::path log = model / "coarse" / "log.csv";
  const int status = SignalAfterRows(train, log, 3, SIGKILL);
  const std::string text = Bytes(log);
  const int rows = static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1;
  ASSERT_TRUE(WIFSIGNALED(status)) << "training finished before it was killed";
  const std::string state = Bytes(model / "coarse" / "state.yaml");
  const auto at = state.find("\nepoch: ") == std::string::npos ? state.rfind("epoch: ", 0)
                                                               : state.find("\nepoch: ") + 1;
  ASSERT_NE(at, std::string::npos) << state;  // the last completed epoch, not best_epoch
  const int saved = std::stoi(state.substr(at + 7));
  EXPECT_GE(saved, rows - 1) << "more than the epoch in progress was lost";

  std::vector<std::string> resume = train;
  resume.push_back("--resume");
  ASSERT_EQ(Run(resume), 0);
  const CsvTable t = CsvTable::Read(log.string());
  ASSERT_EQ(t.rows(), 8u);  // early stopping cannot end it sooner (10 epochs)
  for (std::size_t r = 0; r < t.rows(); ++r)
    EXPECT_EQ(t.Text(r, t.Column("epoch")), std::to_string(r + 1)) << "row " << r;
  EXPECT_TRUE(fs::exists(model / "coarse.pt"));
}

TEST_F(GenerateTest, AnotherSeedIntoTheSameFolderIsRefused) {
  const fs::path out = dir_ / "data";
  ASSERT_EQ(Run(Args(out.string(), 2)), 0);
  std::vector<std::string> other = Args(out.string(), 2);
  other.push_back("--seed");
  other.push_back("99");
  EXPECT_EQ(Run(other), 1);
  EXPECT_EQ(Dataset::Open(out.string()).frames().size(), 2u);
}

// A dataset begun by an older radcam, before the radar's dynamic-property keys existed: its
// fingerprint is another, but its episodes read by today's radcam (the new keys at their
// defaults) are today's, so the same command continues it; with a new key away from its
// default the job is another and is refused.
TEST_F(GenerateTest, ADatasetBegunUnderAnOlderSchemaContinuesWhenItIsTheSameJob) {
  const fs::path out = dir_ / "data";
  ASSERT_EQ(Run(Args(out.string(), 2)), 0);
  std::string yaml = Bytes(out / "dataset.yaml");
  const std::string keys =
      "\\n      dynamic_property: false\\n      stationary_below_mps: 0.5\\n      "
      "stationary_candidate_share: 0.36";
  const std::size_t at = yaml.find(keys);
  ASSERT_NE(at, std::string::npos) << "the rig's stored scenario has no dynamic-property keys";
  yaml.erase(at, keys.size());
  const std::size_t fp = yaml.find("fingerprint: \"");
  ASSERT_NE(fp, std::string::npos);
  yaml.replace(fp + 14, 16, "0123456789abcdef");  // what the older radcam's hash was
  std::ofstream(out / "dataset.yaml", std::ios::trunc) << yaml;
  // ... and interrupted before its second frame was listed.
  std::string manifest = Bytes(out / "frames.csv");
  manifest.erase(manifest.find_last_of('\n', manifest.size() - 2) + 1);
  std::ofstream(out / "frames.csv", std::ios::trunc) << manifest;
  ASSERT_EQ(Dataset::Open(out.string()).frames().size(), 1u);

  std::string log;
  ASSERT_EQ(Run(Args(out.string(), 2), "", &log), 0) << log;
  EXPECT_NE(log.find("was begun by an older radcam"), std::string::npos) << log;
  EXPECT_NE(log.find("wrote 1 frames (2 in all)"), std::string::npos) << log;
  EXPECT_EQ(Dataset::Open(out.string()).frames().size(), 2u);
  EXPECT_EQ(Dataset::Open(out.string()).info().fingerprint, "0123456789abcdef");
  std::vector<std::string> other = Args(out.string(), 2);
  other.push_back("--set");
  other.push_back("station.radar.model.dynamic_property=true");
  EXPECT_EQ(Run(other, "", &log), 1);
  EXPECT_NE(log.find("holds a dataset made by another job"), std::string::npos) << log;
  EXPECT_EQ(Dataset::Open(out.string()).frames().size(), 2u);
}

// Seeds are unsigned 64-bit decimal integers at every command; CLI11 alone would wrap "-3" into
// 2^64 - 3 and read "010" as octal.
TEST_F(GenerateTest, MalformedSeedsAreRefusedByEveryCommand) {
  for (const std::string command : {"generate", "train", "eval"}) {
    for (const std::string seed : {"-3", "010", "1.5", "18446744073709551616"}) {
      std::string output;
      EXPECT_EQ(Run({command, "--seed", seed}, "", &output), 2) << command << " " << seed;
      EXPECT_NE(
          output.find("--seed: expected a decimal integer in [0, 2^64 - 1], got '" + seed + "'"),
          std::string::npos)
          << output;
    }
  }
  std::string output;
  Run({"generate", "--seed", "18446744073709551615"}, "", &output);
  EXPECT_EQ(output.find("--seed:"), std::string::npos) << output;
}

TEST_F(GenerateTest, ShardsAreDisjointReproducibleAndTogetherTheWhole) {
  const fs::path whole = dir_ / "whole", s0 = dir_ / "s0", s1 = dir_ / "s1", s0b = dir_ / "s0b";
  ASSERT_EQ(Run(Args(whole.string(), 8)), 0);
  for (const auto& [folder, shard] :
       {std::pair{s0, "0/2"}, std::pair{s1, "1/2"}, std::pair{s0b, "0/2"}}) {
    std::vector<std::string> a = Args(folder.string(), 8);
    a.push_back("--shard");
    a.push_back(shard);
    ASSERT_EQ(Run(a), 0) << shard;
  }
  const Dataset d0 = Dataset::Open(s0.string()), d1 = Dataset::Open(s1.string());
  std::set<std::string> ids0, ids1;
  for (const auto& f : d0.frames()) ids0.insert(f.id);
  for (const auto& f : d1.frames()) ids1.insert(f.id);
  EXPECT_EQ(ids0.size(), 4u);
  EXPECT_EQ(ids1.size(), 4u);
  for (const auto& id : ids0) EXPECT_FALSE(ids1.count(id)) << id;
  // Reproducible: the same shard twice gives the same files.
  ExpectSameFiles(s0, s0b);
  // Read together they are the unsharded dataset, frame for frame.
  const Dataset both = Dataset::Open(std::vector<std::string>{s0.string(), s1.string()});
  const Dataset all = Dataset::Open(whole.string());
  ASSERT_EQ(both.frames().size(), 8u);
  for (const FrameEntry& f : all.frames()) {
    const auto it = std::find_if(both.frames().begin(), both.frames().end(),
                                 [&](const FrameEntry& g) { return g.id == f.id; });
    ASSERT_NE(it, both.frames().end()) << f.id;
    EXPECT_EQ(Bytes(fs::path(it->folder) / it->radar), Bytes(whole / f.radar)) << f.id;
    EXPECT_EQ(Bytes(fs::path(it->folder) / it->image), Bytes(whole / f.image)) << f.id;
  }
}

TEST_F(GenerateTest, ShardAutoReadsSlurmAndKubernetesIndices) {
  const fs::path slurm = dir_ / "slurm", k8s = dir_ / "k8s";
  std::vector<std::string> a = Args(slurm.string(), 6);
  a.push_back("--shard");
  a.push_back("auto");
  ASSERT_EQ(Run(a, "SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=3"), 0);
  const Dataset ds = Dataset::Open(slurm.string());
  EXPECT_EQ(ds.info().shard_index, 2);
  EXPECT_EQ(ds.info().shard_count, 3);
  EXPECT_EQ(ds.frames().size(), 2u);

  std::vector<std::string> b = Args(k8s.string(), 6);
  b.insert(b.end(), {"--shard", "auto", "--shard-count", "2"});
  ASSERT_EQ(Run(b, "JOB_COMPLETION_INDEX=1"), 0);
  EXPECT_EQ(Dataset::Open(k8s.string()).info().shard_index, 1);
  std::vector<std::string> c = Args((dir_ / "none").string(), 6);
  c.insert(c.end(), {"--shard", "auto"});
  EXPECT_EQ(Run(c, "JOB_COMPLETION_INDEX=1"), 1);  // N is missing
  EXPECT_EQ(Run(c, "env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX"), 1);
  std::vector<std::string> bad = Args((dir_ / "bad").string(), 6);
  bad.insert(bad.end(), {"--shard", "2/2"});
  EXPECT_EQ(Run(bad), 1);
}

}  // namespace
}  // namespace radcam
