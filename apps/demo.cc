#include "demo.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <Eigen/Geometry>

#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/folder_lock.h"
#include "radcam/core/format.h"
#include "radcam/eval/compare.h"

extern char** environ;

namespace radcam::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Plan {
  int train_frames, val_frames, test_frames;
  int epochs;             // per stage: a fixed count, so the demo's model is the same everywhere
  double budget_minutes;  // per stage, a cap for slow or busy machines
  int decalibrations;     // static protocol
};

// About 15 minutes of work on a quiet 2-core machine after the build (an epoch takes ~50 s
// there); --quick is the integration test's plan (a minute or so).
constexpr Plan kFull{6000, 500, 1000, 5, 8, 12};
constexpr Plan kQuick{60, 24, 120, 1, 1, 4};

// The known decalibration the calibrate step starts from, degrees (within the trained ranges).
constexpr double kCalibrateTilt = 4, kCalibratePan = -5, kCalibrateRoll = 2;

// The radcam beside this radcam-learn (learn_commands.h): each step may be either's command.
std::string RadcamPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find the radcam executable (/proc/self/exe): " + ec.message());
  return (p.parent_path() / "radcam").string();
}

std::string Quoted(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    const bool plain = a.find_first_of(" '\"$\\") == std::string::npos && !a.empty();
    s += (s.empty() ? "" : " ") + (plain ? a : "'" + a + "'");
  }
  return s;
}

// Runs `radcam ARGS...` and throws when it fails, naming the step and the command to rerun.
void RunStep(const std::string& self, const std::string& title, std::vector<std::string> args) {
  args.insert(args.begin(), "radcam");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) throw Error(title + ": cannot start " + self + ": " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error(title + ": waitpid failed: " + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string how = WIFSIGNALED(status)
                              ? "was stopped by signal " + std::to_string(WTERMSIG(status))
                              : "failed with exit code " + std::to_string(WEXITSTATUS(status));
  throw Error(title + " " + how + " (the step was: " + Quoted(args) +
              "); run radcam demo again to continue from this step");
}

// The station's true extrinsic decalibrated by the known angles, as calibrate's --extrinsic file.
void WriteDecalibratedExtrinsic(const std::string& dataset, const std::string& path) {
  const Dataset d = Dataset::Open(dataset);
  if (d.info().rigs.empty()) throw Error(dataset + ": no rig in dataset.yaml");
  Decalibration dec;
  dec.angles = {kCalibrateTilt, kCalibratePan, kCalibrateRoll};
  const Eigen::Matrix4d H =
      Decalibrate(dec, Eigen::Isometry3d(d.info().rigs.front().T_camera_radar)).matrix();
  std::ostringstream y;
  y << "# the true extrinsic of " << dataset << " decalibrated by tilt " << kCalibrateTilt
    << ", pan " << kCalibratePan << ", roll " << kCalibrateRoll << " deg\nT_camera_radar:\n";
  for (int r = 0; r < 4; ++r) {
    y << "  - [";
    for (int c = 0; c < 4; ++c) y << (c ? ", " : "") << FormatNumber(H(r, c));
    y << "]\n";
  }
  WriteFileAtomically(path, y.str());
}

// The summary lines of calibrate's output file (frames used, spread, errors against the truth).
std::string CalibrationLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the calibration just written");
  std::string line, out;
  while (std::getline(in, line)) {
    for (const char* key :
         {"correction_", "frames_used", "spread_", "standard_error_", "frames_outside_", "trusted",
          "# not trusted", "refinement_", "refine_", "error_"}) {
      if (line.rfind(key, 0) == 0) {
        out += line + "\n";
        break;
      }
    }
  }
  return out;
}

// Where the demo writes: its folder, the datasets, the model.
struct Layout {
  fs::path out;
  std::string data, model;
  std::string threads;  // --threads, passed to every step
};

struct Step {
  std::string title;
  std::vector<std::string> args;  // a radcam subcommand line
  std::function<void()> before;   // run before the step, if set
};

void AddGenerateSteps(const Plan& p, const Layout& l, std::vector<Step>* steps) {
  const std::vector<std::string> small = {"--set", "sampling.image_width_px=240", "--set",
                                          "sampling.image_height_px=150"};
  auto generate = [&](const std::string& name, const std::string& scenario, int frames, int seed,
                      std::vector<std::string> extra) {
    std::vector<std::string> a = {"generate",
                                  "--scenario",
                                  scenario,
                                  "--out",
                                  l.data + "/" + name,
                                  "--frames",
                                  std::to_string(frames),
                                  "--seed",
                                  std::to_string(seed)};
    a.insert(a.end(), small.begin(), small.end());
    a.insert(a.end(), extra.begin(), extra.end());
    steps->push_back(
        {"generate " + name + " (" + scenario + ", " + std::to_string(frames) + " frames)", a,
         nullptr});
  };
  generate("train", "a9-gantry", p.train_frames, 101, {});
  generate("val", "a9-gantry", p.val_frames, 102, {});
  // T1: the same station, another seed and a later time window of the traffic.
  generate("T1", "a9-gantry", p.test_frames, 103, {"--set", "traffic.warmup_s=900"});
  generate("T2", "a9-gantry-b", p.test_frames, 104, {});
}

void AddTrainStep(const Plan& p, const Layout& l, std::vector<Step>* steps) {
  // A finished model is kept; an interrupted one resumes from its checkpoints.
  if (fs::exists(fs::path(l.model) / "fine.pt")) return;
  std::vector<std::string> a = {"train",
                                "--data",
                                l.data + "/train",
                                "--val",
                                l.data + "/val",
                                "--out",
                                l.model,
                                "--epochs",
                                std::to_string(p.epochs),
                                "--budget-minutes",
                                FormatNumber(p.budget_minutes),
                                "--threads",
                                l.threads};
  if (fs::exists(fs::path(l.model) / "coarse" / "state.yaml")) a.push_back("--resume");
  steps->push_back({"train the cascade (" + std::to_string(p.epochs) +
                        " epochs per stage, at most " + FormatNumber(p.budget_minutes) +
                        " min each)",
                    a, nullptr});
}

// The random and static protocols on T1 and T2; their reports become the index's table rows.
void AddEvalSteps(const Plan& p, const Layout& l, std::vector<Step>* steps,
                  std::vector<eval::ReportRow>* rows) {
  for (const char* set : {"T1", "T2"}) {
    for (const char* protocol : {"random", "static"}) {
      const std::string report = (l.out / "reports" / (std::string(set) + "-" + protocol)).string();
      std::vector<std::string> a = {"eval",  "--data",     l.data + "/" + set, "--model",
                                    l.model, "--protocol", protocol,           "--out",
                                    report,  "--threads",  l.threads};
      if (std::string(protocol) == "static") {
        a.push_back("--decalibrations");
        a.push_back(std::to_string(p.decalibrations));
      }
      steps->push_back({std::string("evaluate ") + protocol + " protocol on " + set, a, nullptr});
      rows->push_back({std::string(set) + " " + protocol, report});
    }
  }
}

void AddCalibrateStep(const Layout& l, std::vector<Step>* steps) {
  const std::string initial = (l.out / "calibrate" / "T1-initial.yaml").string();
  const std::string corrected = (l.out / "calibrate" / "T1-corrected.yaml").string();
  const fs::path out = l.out;
  const std::string t1 = l.data + "/T1";
  steps->push_back({"calibrate T1's station from a known decalibration",
                    {"calibrate", "--data", t1, "--model", l.model, "--extrinsic", initial,
                     // --force: the index shows what calibrate says, trusted or not.
                     "--out", corrected, "--threads", l.threads, "--force"},
                    [out, t1, initial] {
                      fs::create_directories(out / "calibrate");
                      WriteDecalibratedExtrinsic(t1, initial);
                    }});
  // The same, with the geometric refinement after the cascade (docs/refine.md).
  steps->push_back(
      {"calibrate T1's station again, refined against the moving vehicles",
       {"calibrate", "--data", t1, "--model", l.model, "--extrinsic", initial, "--refine", "--out",
        (l.out / "calibrate" / "T1-refined.yaml").string(), "--threads", l.threads, "--force"},
       nullptr});
}

// Runs the steps in order, each in a child process; their wall times, seconds.
std::vector<std::pair<std::string, double>> RunSteps(const std::string& self,
                                                     const std::vector<Step>& steps) {
  std::vector<std::pair<std::string, double>> timings;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto t0 = Clock::now();
    std::fprintf(stderr, "\n[demo %zu/%zu] %s\n", i + 1, steps.size(), steps[i].title.c_str());
    if (steps[i].before) steps[i].before();
    RunStep(self, "step " + std::to_string(i + 1) + " (" + steps[i].title + ")", steps[i].args);
    timings.emplace_back(steps[i].title, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return timings;
}

// index.md: the evaluation table, the calibration, the training and what ran.
std::string Index(const Plan& p, const Layout& l, const std::vector<eval::ReportRow>& rows,
                  const std::vector<std::pair<std::string, double>>& timings) {
  eval::CompareOptions co;
  co.title = "radcam demo";
  co.relative_to = l.out.string();
  std::string index = eval::CompareReports(rows, co);
  std::ostringstream more;
  more << "\n## Calibrating T1's station\n\nThe cascade ran over T1's frames starting from the "
          "true extrinsic decalibrated by tilt "
       << kCalibrateTilt << ", pan " << kCalibratePan << ", roll " << kCalibrateRoll
       << " deg ([initial](calibrate/T1-initial.yaml)); the corrected extrinsic, with its "
          "error against the truth, the frames used, the spread of the per-frame "
          "estimates and whether calibrate trusts the result: "
          "[calibrate/T1-corrected.yaml](calibrate/T1-corrected.yaml):\n\n```\n"
       << CalibrationLines((l.out / "calibrate" / "T1-corrected.yaml").string()) << "```\n"
       << "\nThe same with `--refine`: the cascade's correction refined over the station's "
          "frames against the lower edges of its moving vehicles (`docs/refine.md` in the "
          "source tree): "
          "[calibrate/T1-refined.yaml](calibrate/T1-refined.yaml):\n\n```\n"
       << CalibrationLines((l.out / "calibrate" / "T1-refined.yaml").string()) << "```\n"
       << "\n## Training\n\n[Learning curves](model/learning_curves.png), "
          "[training config](model/train.yaml), logs per stage in `model/coarse/log.csv` and "
          "`model/fine/log.csv`.\n\n![Learning curves](model/learning_curves.png)\n"
       << "\n## What ran\n\n| step | wall time, s |\n|---|---|\n";
  for (const auto& [title, seconds] : timings)
    more << "| " << title << " | " << FormatNumber(std::round(seconds)) << " |\n";
  more << "\nSteps skipped because their results were already there take no time. Datasets "
          "are in `data/`: training "
       << p.train_frames << " frames, validation " << p.val_frames << ", T1 and T2 "
       << p.test_frames << " each, stored at 240x150 (the network's input size).\n";
  return index + more.str();
}

}  // namespace

std::string RunDemo(const DemoOptions& options) {
  const Plan p = options.quick ? kQuick : kFull;
  Layout l;
  l.out = fs::absolute(!options.out.empty() ? options.out
                       : options.quick      ? "out/demo-quick"
                                            : "out/demo");
  l.data = (l.out / "data").string();
  l.model = (l.out / "model").string();
  l.threads = std::to_string(options.threads);
  const FolderLock lock(l.out.string(), "radcam demo");
  std::vector<Step> steps;
  std::vector<eval::ReportRow> rows;
  AddGenerateSteps(p, l, &steps);
  AddTrainStep(p, l, &steps);
  AddEvalSteps(p, l, &steps, &rows);
  AddCalibrateStep(l, &steps);
  const auto timings = RunSteps(RadcamPath(), steps);
  const fs::path index = l.out / "index.md";
  WriteFileAtomically(index.string(), Index(p, l, rows, timings));
  return index.string();
}

}  // namespace radcam::apps
