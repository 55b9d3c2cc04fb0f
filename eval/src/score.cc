#include "radcam/eval/score.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/core/random.h"
#include "radcam/core/rigid.h"
#include "radcam/eval/evaluate.h"
#include "radcam/formats/extrinsic_file.h"
#include "radcam/formats/registry.h"

namespace radcam::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// What runs a case: radcam's own or a user's command.
struct Calibrator {
  enum Kind { kIdentity, kRadcam, kCommand } kind = kIdentity;
  bool refine = false;
  bool refine_alone = false;  // builtin:refine: from the given extrinsic, the cascade's unused
  std::string model, command;
};

Calibrator ParseCalibrator(const std::string& spec) {
  Calibrator c;
  if (spec.rfind("builtin:", 0) != 0) {
    if (spec.empty()) throw Error("--calibrator must not be empty");
    c.kind = Calibrator::kCommand;
    c.command = spec;
    return c;
  }
  const std::string rest = spec.substr(8);
  if (rest == "identity") return c;
  for (const char* name : {"radcam-refine:", "radcam:", "refine:"}) {
    if (rest.rfind(name, 0) == 0 && rest.size() > std::string(name).size()) {
      c.kind = Calibrator::kRadcam;
      c.refine = std::string(name) != "radcam:";
      c.refine_alone = std::string(name) == "refine:";
      c.model = rest.substr(std::string(name).size());
      return c;
    }
  }
  throw Error("--calibrator '" + spec +
              "': the built-in calibrators are builtin:identity, builtin:radcam:MODEL, "
              "builtin:radcam-refine:MODEL and builtin:refine:MODEL (MODEL: a shipped model's "
              "name or a model folder)");
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

// Runs `command` through /bin/sh in its own process group, stdout and stderr into files; kills
// the group after limit_s. Returns "" when it exited 0, else why not.
std::string RunCommand(const std::string& command, const std::string& stdout_path,
                       const std::string& stderr_path, double limit_s) {
  const pid_t pid = fork();
  if (pid < 0) return "could not start (fork failed)";
  if (pid == 0) {
    setpgid(0, 0);
    const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) dup2(out, 1);
    if (err >= 0) dup2(err, 2);
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  const auto start = Clock::now();
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::duration<double>(Clock::now() - start).count() > limit_s) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return "timed out after " + FormatNumber(limit_s) + " s";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    return code == 0 ? "" : "crashed (exit " + std::to_string(code) + ")";
  }
  if (WIFSIGNALED(status)) return "crashed (signal " + std::to_string(WTERMSIG(status)) + ")";
  return "crashed";
}

json ErrorJson(const RotationError& e) {
  return {{"tilt_deg", e.tilt_deg},
          {"pan_deg", e.pan_deg},
          {"roll_deg", e.roll_deg},
          {"total_deg", e.total_deg}};
}

RotationError ErrorFromJson(const json& j) {
  return {j.at("tilt_deg").get<double>(), j.at("pan_deg").get<double>(),
          j.at("roll_deg").get<double>(), j.at("total_deg").get<double>()};
}

json CaseJson(const CaseResult& c) {
  return {{"set", c.set},
          {"id", c.id},
          {"frames", c.frames},
          {"decalibration_deg",
           {c.decalibration.tilt_deg, c.decalibration.pan_deg, c.decalibration.roll_deg}},
          {"ok", c.ok},
          {"failure", c.failure},
          {"stderr_tail", c.stderr_tail},
          {"initial", ErrorJson(c.initial)},
          {"error", ErrorJson(c.error)},
          {"translation_error_m", c.translation_error_m},
          {"seconds", c.seconds}};
}

CaseResult CaseFromJson(const json& j) {
  CaseResult c;
  c.set = j.at("set").get<std::string>();
  c.id = j.at("id").get<std::string>();
  c.frames = j.at("frames").get<int>();
  const auto d = j.at("decalibration_deg").get<std::vector<double>>();
  if (d.size() == 3) c.decalibration = {d[0], d[1], d[2]};
  c.ok = j.at("ok").get<bool>();
  c.failure = j.at("failure").get<std::string>();
  c.stderr_tail = j.at("stderr_tail").get<std::string>();
  c.initial = ErrorFromJson(j.at("initial"));
  c.error = ErrorFromJson(j.at("error"));
  c.translation_error_m = j.at("translation_error_m").get<double>();
  c.seconds = j.at("seconds").get<double>();
  return c;
}

// One case before it runs: its frames and decalibration.
struct CasePlan {
  CaseResult result;
  std::vector<const FrameEntry*> frames;
  Decalibration decalibration;
  Eigen::Isometry3d truth, initial;
  std::string folder;
};

// A drive: a rig on a vehicle (moving_rig), or a recording imported with a rig per distinct
// extrinsic (nuScenes: every keyframe its own). A synthetic set of several rigs is stations.
bool IsDrive(const Dataset& d) {
  return d.info().moving_rig ||
         (d.info().source == DatasetSource::kRecorded && d.info().rigs.size() > 1);
}

// Whether frames a and b (a before b in the dataset) belong to one drive: the same folder, later
// and within 10 s, and, for ids as radcam generates them (e0003-000017), the same episode.
// Recorded ids (nuScenes' tokens) say nothing of the drive: time alone decides there.
bool SameDrive(const FrameEntry& a, const FrameEntry& b) {
  const auto episode = [](const std::string& id) {
    const std::size_t dash = id.rfind('-');
    return dash == std::string::npos ? std::string() : id.substr(0, dash);
  };
  return a.folder == b.folder && episode(a.id) == episode(b.id) && b.time_s > a.time_s &&
         b.time_s - a.time_s < 10;
}

// Cases spread evenly over the set's frames; a case's frames are consecutive frames of one rig
// (a station), or of one drive (a moving rig: every frame has a rig of its own on reading).
std::vector<CasePlan> PlanCases(const Suite& suite, std::size_t set_index, const Dataset& d,
                                const std::string& out) {
  const SuiteSet& set = suite.sets[set_index];
  const bool drive = IsDrive(d);
  const std::vector<FrameEntry>& frames = d.frames();
  if (frames.empty()) throw Error("suite set '" + set.name + "': the dataset has no frames");
  DecalibrationOptions range;
  range.tilt_min_deg = -suite.tilt_deg, range.tilt_max_deg = suite.tilt_deg;
  range.pan_min_deg = -suite.pan_deg, range.pan_max_deg = suite.pan_deg;
  range.roll_min_deg = -suite.roll_deg, range.roll_max_deg = suite.roll_deg;
  range.translation_m = suite.translation_m;
  DecalibrationSampler sampler(range, Rng::DeriveSeed(suite.seed, set_index));
  std::vector<CasePlan> plans;
  const std::size_t n = frames.size();
  for (int k = 0; k < suite.cases_per_set; ++k) {
    CasePlan p;
    std::size_t start = static_cast<std::size_t>(k) * n / suite.cases_per_set;
    const auto together = [&](std::size_t a, std::size_t b) {
      return drive ? SameDrive(frames[a], frames[b]) : frames[b].rig_id == frames[a].rig_id;
    };
    std::size_t lo = start, hi = start;  // the rig's (the drive's) run of frames around start
    while (lo > 0 && together(lo - 1, lo)) --lo;
    while (hi + 1 < n && together(hi, hi + 1)) ++hi;
    const std::size_t run = hi - lo + 1;
    const std::size_t want =
        suite.frames_per_case == 0 ? run : std::min<std::size_t>(run, suite.frames_per_case);
    if (suite.frames_per_case == 0) start = lo;
    start = std::min(start, hi + 1 - want);
    for (std::size_t i = start; i < start + want; ++i) p.frames.push_back(&frames[i]);
    p.decalibration = sampler.Sample();
    // A drive's truth: its first frame's extrinsic (the decalibration turns every frame's alike).
    p.truth = ToRigidTransform(d.rig(p.frames.front()->rig_id).T_camera_radar, "T_camera_radar");
    p.initial = Decalibrate(p.decalibration, p.truth);
    char id[64];
    std::snprintf(id, sizeof(id), "%s-%03d", set.name.c_str(), k);
    p.result.set = set.name;
    p.result.id = id;
    p.result.frames = static_cast<int>(want);
    p.result.decalibration = p.decalibration.angles;
    p.folder = (fs::path(out) / "cases" / set.name / id).string();
    plans.push_back(std::move(p));
  }
  return plans;
}

// The case folder: data/ (the frames, its rig's extrinsic the decalibrated one), the initial
// extrinsic in every form, and case.yaml saying what is where. Truth never enters it.
void WriteCase(const CasePlan& p, const Dataset& d, const std::vector<std::string>& exports) {
  const fs::path folder(p.folder);
  fs::create_directories(folder);
  const RigRecord& source = d.rig(p.frames.front()->rig_id);
  RigRecord rig;
  rig.id = 0;
  rig.camera = source.camera;
  rig.T_camera_radar = p.initial.matrix();
  // The radar's pose as surveyed; the camera's as the decalibrated extrinsic puts it (what a
  // station whose camera drifted believes), so that the poses do not give the truth away.
  rig.T_world_radar = source.T_world_radar;
  rig.T_world_camera = source.T_world_radar * p.initial.inverse().matrix();
  const bool drive = IsDrive(d);
  DatasetInfo info;
  info.source = DatasetSource::kRecorded;
  info.name = p.result.id;
  info.description = "radcam score case: the frames with a decalibrated extrinsic";
  info.generator = "radcam score";
  info.fingerprint = p.result.id;
  info.moving_rig = drive;
  DatasetWriter writer((folder / "data").string(), info);
  writer.PutRig(rig);
  for (const FrameEntry* e : p.frames) {
    if (writer.HasFrame(e->id)) continue;
    FrameEntry entry;
    entry.id = e->id;
    entry.time_s = e->time_s;
    entry.rig_id = 0;
    if (drive) {  // each frame's own extrinsic, turned by the case's decalibration
      const RigRecord& own = d.rig(e->rig_id);
      const Eigen::Isometry3d initial =
          Decalibrate(p.decalibration, ToRigidTransform(own.T_camera_radar, "T_camera_radar"));
      entry.T_camera_radar = initial.matrix();
      entry.T_world_camera = own.T_world_camera * own.T_camera_radar * initial.inverse().matrix();
    }
    const std::string ext = fs::path(e->image).extension() == ".jpg" ? "jpg" : "png";
    writer.WriteFrame(entry, d.ReadImage(*e), d.ReadRadar(*e), nullptr, ext);
  }
  std::string layouts = "data";
  std::optional<Dataset> data;  // read back once, only when a layout is still to be written
  for (const std::string& format : exports) {
    layouts += ", " + format;
    if (fs::exists(folder / format)) continue;
    if (!data) data = Dataset::Open((folder / "data").string());
    Export(format, *data, (folder / format).string());
  }
  const CameraModel camera = source.camera.Model();
  WriteFileAtomically((folder / "initial.yaml").string(),
                      FormatExtrinsic(p.initial, ExtrinsicFormat::kRadcam));
  WriteFileAtomically((folder / "initial.opencv.yaml").string(),
                      FormatExtrinsic(p.initial, ExtrinsicFormat::kOpenCv));
  WriteFileAtomically((folder / "initial.kitti.txt").string(),
                      FormatExtrinsic(p.initial, ExtrinsicFormat::kKitti, &camera));
  WriteFileAtomically((folder / "initial.ros.yaml").string(),
                      FormatExtrinsic(p.initial, ExtrinsicFormat::kRos));
  std::ostringstream c;
  c << "# A radcam score case (docs/score.md). Correct the initial extrinsic from the frames and\n"
    << "# write T_camera_radar to the answer path in any form of initial.*: radcam, opencv,\n"
    << "# kitti or ros.\n"
    << "id: " << p.result.id << "\nframes: " << p.frames.size() << "\ndata: data\n";
  if (drive) {
    c << "# A drive: every frame has its own extrinsic (data/frames.csv, one decalibration for\n"
      << "# all); initial.* and the answer are the first frame's.\ndrive: true\n";
  }
  c << "initial: {radcam: initial.yaml, opencv: initial.opencv.yaml, kitti: initial.kitti.txt, "
       "ros: initial.ros.yaml}\n"
    << "layouts: [" << layouts
    << "]  # the frames as radcam's dataset and in these tools' layouts\n"
    << "camera: {width_px: " << camera.width << ", height_px: " << camera.height
    << ", fx_px: " << FormatNumber(camera.K()(0, 0))
    << ", fy_px: " << FormatNumber(camera.K()(1, 1))
    << ", cx_px: " << FormatNumber(camera.K()(0, 2))
    << ", cy_px: " << FormatNumber(camera.K()(1, 2)) << "}\n";
  WriteFileAtomically((folder / "case.yaml").string(), c.str());
}

// Runs the calibrator on a written case and scores its answer.
void RunCase(const Calibrator& calibrator, const ScoreOptions& o, double limit_s, CasePlan* p) {
  const fs::path folder(p->folder);
  const std::string answer = (folder / "answer.yaml").string();
  fs::remove(answer);
  const auto t0 = Clock::now();
  CaseResult& r = p->result;
  r.initial = RotationErrorDeg(p->initial.linear(), p->truth.linear());
  Eigen::Isometry3d estimate = p->initial;
  std::string failure;
  try {
    switch (calibrator.kind) {
      case Calibrator::kIdentity:
        WriteFileAtomically(answer, FormatExtrinsic(p->initial, ExtrinsicFormat::kRadcam));
        break;
      case Calibrator::kRadcam: {
        CalibrateOptions co;
        co.threads = o.threads;
        co.refine = calibrator.refine;
        co.refine_from_given = calibrator.refine_alone;
        try {
          const Calibration c = Calibrate({(folder / "data").string()}, calibrator.model, co,
                                          [](const std::string&) {});
          WriteCalibration(c, answer, /*force=*/true);
        } catch (const Error& e) {  // the cascade declines the case: no answer, not a bad one
          failure = std::string("refused: ") + e.what();
        }
        break;
      }
      case Calibrator::kCommand: {
        std::string cmd = calibrator.command;
        if (cmd.find("{case}") == std::string::npos && cmd.find("{out}") == std::string::npos) {
          cmd += " {case} {out}";
        }
        cmd = Replace(Replace(cmd, "{case}", ShellQuote(p->folder)), "{out}", ShellQuote(answer));
        failure = RunCommand(cmd, (folder / "stdout.txt").string(),
                             (folder / "stderr.txt").string(), limit_s);
        r.stderr_tail = ReadFileTail((folder / "stderr.txt").string(), 1500);
        break;
      }
    }
    if (failure.empty()) {
      if (!fs::is_regular_file(answer)) {
        failure = "wrote no answer";
      } else {
        estimate = ParseExtrinsicAnyForm(ReadWholeFile(answer), answer);
      }
    }
  } catch (const Error& e) {
    failure = failure.empty() ? std::string("bad answer: ") + e.what() : failure;
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.ok = failure.empty();
  r.failure = failure;
  if (r.ok) {
    r.error = RotationErrorDeg(estimate.linear(), p->truth.linear());
    r.translation_error_m = (estimate.translation() - p->truth.translation()).norm();
  }
  WriteFileAtomically((folder / "result.json").string(), CaseJson(r).dump(1) + "\n");
}

SetScore ScoreSet(const Suite& suite, const std::string& name, const std::vector<CaseResult>& all) {
  SetScore s;
  s.name = name;
  std::vector<RotationError> errors, initial;
  double seconds = 0;
  for (const CaseResult& c : all) {
    if (c.set != name) continue;
    ++s.cases;
    seconds += c.seconds;
    initial.push_back(c.initial);
    if (c.ok) {
      errors.push_back(c.error);
    } else {
      ++s.failures;
    }
  }
  s.seconds_per_case = s.cases ? seconds / s.cases : 0;
  const Summary e = Summarise(errors);
  s.median = e.median, s.mean = e.mean, s.p95 = e.p95;
  s.initial_median = Summarise(initial).median;
  const SuiteThresholds& t = suite.thresholds;
  auto fail = [&](const std::string& what, double value, double limit, const std::string& unit) {
    s.threshold_failures.push_back(what + " " + FormatFixed(value, 2) + " > " +
                                   FormatFixed(limit, 2) + unit);
  };
  const double share = s.cases ? static_cast<double>(s.failures) / s.cases : 0;
  if (share > t.max_failure_share) fail("failure share", share, t.max_failure_share, "");
  if (!errors.empty() && t.median_total_deg >= 0 && s.median.total_deg > t.median_total_deg) {
    fail("median total", s.median.total_deg, t.median_total_deg, " deg");
  }
  if (!errors.empty() && t.p95_total_deg >= 0 && s.p95.total_deg > t.p95_total_deg) {
    fail("p95 total", s.p95.total_deg, t.p95_total_deg, " deg");
  }
  return s;
}

std::string Xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:  // control characters other than tab and newline are not allowed in XML 1.0
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') {
          out += '?';
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string Junit(const ScoreReport& r) {
  std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  char host[256] = "localhost";
  if (gethostname(host, sizeof(host) - 1) != 0 || host[0] == 0)
    std::snprintf(host, 10, "localhost");
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
  int id = 0;
  for (const SetScore& s : r.sets) {
    double time = 0;
    for (const CaseResult& c : r.cases) time += c.set == s.name ? c.seconds : 0;
    const long failures = s.failures + (s.threshold_failures.empty() ? 0 : 1);
    x << "  <testsuite package=\"radcam.score." << Xml(r.suite) << "\" id=\"" << id++
      << "\" name=\"" << Xml(s.name) << "\" timestamp=\"" << stamp << "\" hostname=\"" << Xml(host)
      << "\" tests=\"" << s.cases + 1 << "\" failures=\"" << failures << "\" errors=\"0\" time=\""
      << FormatFixed(time, 3) << "\">\n"
      << "    <properties>\n      <property name=\"calibrator\" value=\"" << Xml(r.calibrator)
      << "\"/>\n    </properties>\n";
    for (const CaseResult& c : r.cases) {
      if (c.set != s.name) continue;
      x << "    <testcase name=\"" << Xml(c.id) << "\" classname=\"" << Xml(r.suite + "." + s.name)
        << "\" time=\"" << FormatFixed(c.seconds, 3) << "\"";
      if (c.ok) {
        x << "/>\n";
      } else {
        x << ">\n      <failure type=\"calibrator\" message=\"" << Xml(c.failure) << "\">"
          << Xml(c.stderr_tail) << "</failure>\n    </testcase>\n";
      }
    }
    x << "    <testcase name=\"thresholds\" classname=\"" << Xml(r.suite + "." + s.name)
      << "\" time=\"0\"";
    if (s.threshold_failures.empty()) {
      x << "/>\n";
    } else {
      std::string all;
      for (const std::string& f : s.threshold_failures) all += (all.empty() ? "" : "; ") + f;
      x << ">\n      <failure type=\"threshold\" message=\"" << Xml(all)
        << "\"/>\n    </testcase>\n";
    }
    x << "    <system-out>median total " << FormatFixed(s.median.total_deg, 2) << " deg over "
      << s.cases - s.failures << " scored cases</system-out>\n    <system-err></system-err>\n"
      << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

std::string Markdown(const ScoreReport& r) {
  std::ostringstream m;
  m << "# radcam score: " << r.suite << "\n\ncalibrator: `" << r.calibrator << "`; "
    << (r.passed ? "**passed**" : "**failed**") << "\n\n"
    << "| set | cases | failures | initial median | median tilt / pan / roll | median total | mean "
       "total | p95 total | s per case | thresholds |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SetScore& s : r.sets) {
    std::string t = "pass";
    if (!s.threshold_failures.empty()) {
      t = "**";
      for (const std::string& f : s.threshold_failures) t += (t.size() > 2 ? "; " : "") + f;
      t += "**";
    }
    m << "| " << s.name << " | " << s.cases << " | " << s.failures << " | "
      << FormatFixed(s.initial_median.total_deg, 2) << " | " << FormatFixed(s.median.tilt_deg, 2)
      << " / " << FormatFixed(s.median.pan_deg, 2) << " / " << FormatFixed(s.median.roll_deg, 2)
      << " | " << FormatFixed(s.median.total_deg, 2) << " | " << FormatFixed(s.mean.total_deg, 2)
      << " | " << FormatFixed(s.p95.total_deg, 2) << " | " << FormatFixed(s.seconds_per_case, 1)
      << " | " << t << " |\n";
  }
  m << "\nErrors in degrees against the truth radcam kept back (the rotation of the answer "
       "against the true extrinsic, split into tilt, pan and roll as docs/method.md does).\n";
  bool any = false;
  for (const CaseResult& c : r.cases) {
    if (c.ok) continue;
    if (!any) m << "\n## Failures\n\n";
    any = true;
    m << "- `" << c.id << "`: " << c.failure << "\n";
  }
  return m.str();
}

}  // namespace

ScoreReport Score(const Suite& suite, const ScoreOptions& o,
                  const std::function<std::string(const SuiteSet&)>& dataset_for,
                  const std::function<void(const std::string&)>& log) {
  const Calibrator calibrator = ParseCalibrator(o.calibrator);
  if (o.jobs < 1) throw Error("--jobs must be >= 1, got " + std::to_string(o.jobs));
  ScoreReport report;
  report.suite = suite.name;
  report.calibrator = o.calibrator;
  for (std::size_t i = 0; i < suite.sets.size(); ++i) {
    const SuiteSet& set = suite.sets[i];
    const Dataset d = Dataset::Open(dataset_for(set));
    std::vector<CasePlan> plans = PlanCases(suite, i, d, o.out);
    std::vector<CasePlan*> todo;
    for (CasePlan& p : plans) {
      const fs::path result = fs::path(p.folder) / "result.json";
      if (fs::exists(result)) {
        try {
          p.result = CaseFromJson(json::parse(ReadWholeFile(result.string())));
          continue;
        } catch (const std::exception&) {  // a half-written or foreign file: run it again
        }
      }
      WriteCase(p, d, suite.exports);
      todo.push_back(&p);
    }
    log("set " + set.name + ": " + std::to_string(plans.size()) + " cases (" +
        std::to_string(plans.size() - todo.size()) + " done before)");
    // External calibrators run `jobs` at once; radcam's own cascade uses the cores itself.
    const int workers =
        calibrator.kind == Calibrator::kCommand ? std::min<int>(o.jobs, todo.size()) : 1;
    std::atomic<std::size_t> next{0}, finished{0};
    std::mutex log_mutex;
    auto work = [&] {
      for (std::size_t k = next++; k < todo.size(); k = next++) {
        RunCase(calibrator, o, suite.time_limit_s, todo[k]);
        const CaseResult& r = todo[k]->result;
        std::lock_guard<std::mutex> lock(log_mutex);
        log("  " + r.id + " (" + std::to_string(++finished) + "/" + std::to_string(todo.size()) +
            "): " +
            (r.ok ? "total " + FormatFixed(r.error.total_deg, 2) + " deg (initial " +
                        FormatFixed(r.initial.total_deg, 2) + ")"
                  : r.failure) +
            ", " + FormatFixed(r.seconds, 1) + " s");
      }
    };
    std::vector<std::thread> threads;
    for (int w = 1; w < workers; ++w) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
    for (const CasePlan& p : plans) report.cases.push_back(p.result);
    report.sets.push_back(ScoreSet(suite, set.name, report.cases));
    report.passed = report.passed && report.sets.back().threshold_failures.empty();
  }
  return report;
}

void WriteScoreReport(const ScoreReport& r, const std::string& folder) {
  fs::create_directories(folder);
  json j;
  j["suite"] = r.suite;
  j["calibrator"] = r.calibrator;
  j["passed"] = r.passed;
  for (const SetScore& s : r.sets) {
    j["sets"].push_back({{"name", s.name},
                         {"cases", s.cases},
                         {"failures", s.failures},
                         {"initial_median", ErrorJson(s.initial_median)},
                         {"median", ErrorJson(s.median)},
                         {"mean", ErrorJson(s.mean)},
                         {"p95", ErrorJson(s.p95)},
                         {"seconds_per_case", s.seconds_per_case},
                         {"threshold_failures", s.threshold_failures}});
  }
  for (const CaseResult& c : r.cases) j["cases"].push_back(CaseJson(c));
  WriteFileAtomically((fs::path(folder) / "report.json").string(), j.dump(1) + "\n");
  WriteFileAtomically((fs::path(folder) / "report.md").string(), Markdown(r));
  WriteFileAtomically((fs::path(folder) / "junit.xml").string(), Junit(r));
}

namespace {

struct Run {
  std::string label, suite;
  std::vector<std::string> sets;
  std::vector<double> median, p95, initial;
  std::vector<long> cases, failures;
  double mean_median = 0;
};

Run ReadRun(const std::string& label, const std::string& folder) {
  const std::string path = (fs::path(folder) / "report.json").string();
  Run run;
  run.label = label;
  try {
    const json j = json::parse(ReadWholeFile(path));
    run.suite = j.at("suite").get<std::string>();
    for (const json& s : j.at("sets")) {
      run.sets.push_back(s.at("name").get<std::string>());
      run.median.push_back(s.at("median").at("total_deg").get<double>());
      run.p95.push_back(s.at("p95").at("total_deg").get<double>());
      run.initial.push_back(s.at("initial_median").at("total_deg").get<double>());
      run.cases.push_back(s.at("cases").get<long>());
      run.failures.push_back(s.at("failures").get<long>());
      run.mean_median += run.median.back();
    }
  } catch (const json::exception& e) {
    throw Error(path + ": not a radcam score report (" + e.what() + ")");
  }
  if (run.sets.empty()) throw Error(path + ": a score report without sets");
  run.mean_median /= static_cast<double>(run.sets.size());
  return run;
}

void DrawLeaderboard(const std::vector<Run>& runs, const std::string& path) {
  const int sets = static_cast<int>(runs[0].sets.size()), n = static_cast<int>(runs.size());
  const int bar = 22, group = n * bar + 30, left = 60, top = 40, height = 300;
  cv::Mat img(top + height + 40, std::max(520, left + sets * group + 20 + 200), CV_8UC3,
              cv::Scalar(255, 255, 255));
  double vmax = 0.5;
  for (const Run& r : runs) {
    for (double v : r.median) vmax = std::max(vmax, v);
  }
  for (double v : runs[0].initial) vmax = std::max(vmax, v);
  vmax *= 1.1;
  auto y = [&](double v) { return top + height - static_cast<int>(height * v / vmax); };
  const cv::Scalar colours[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                                {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127}};
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  cv::line(img, {left, top}, {left, top + height}, cv::Scalar(0, 0, 0));
  cv::line(img, {left, top + height}, {left + sets * group, top + height}, cv::Scalar(0, 0, 0));
  for (int k = 0; k <= 4; ++k) {
    const double v = vmax * k / 4;
    cv::putText(img, FormatFixed(v, 1), {5, y(v) + 4}, font, 0.4, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "median total error, deg (dashed: initial)", {left, 20}, font, 0.5,
              cv::Scalar(0, 0, 0));
  for (int s = 0; s < sets; ++s) {
    const int x0 = left + s * group + 15;
    for (int r = 0; r < n; ++r) {
      const double v = s < static_cast<int>(runs[r].median.size()) ? runs[r].median[s] : 0;
      cv::rectangle(img, {x0 + r * bar, y(v)}, {x0 + (r + 1) * bar - 4, top + height},
                    colours[r % 8], cv::FILLED);
    }
    for (int x = x0 - 5; x < x0 + n * bar; x += 8) {
      cv::line(img, {x, y(runs[0].initial[s])}, {x + 4, y(runs[0].initial[s])},
               cv::Scalar(0, 0, 0));
    }
    cv::putText(img, runs[0].sets[s], {x0, top + height + 20}, font, 0.5, cv::Scalar(0, 0, 0));
  }
  for (int r = 0; r < n; ++r) {
    const int ly = top + 10 + 22 * r, lx = left + sets * group + 30;
    cv::rectangle(img, {lx, ly}, {lx + 14, ly + 14}, colours[r % 8], cv::FILLED);
    cv::putText(img, runs[r].label, {lx + 20, ly + 12}, font, 0.45, cv::Scalar(0, 0, 0));
  }
  fs::create_directories(fs::absolute(path).parent_path());
  if (!cv::imwrite(path, img)) throw Error(path + ": cannot write the leaderboard picture");
}

}  // namespace

std::string Leaderboard(const std::vector<std::pair<std::string, std::string>>& rows,
                        const std::string& title, const std::string& picture_path) {
  if (rows.empty()) throw Error("a leaderboard needs at least one score report");
  std::vector<Run> runs;
  for (const auto& [label, folder] : rows) {
    runs.push_back(ReadRun(label, folder));
    if (runs.back().suite != runs[0].suite || runs.back().sets != runs[0].sets) {
      throw Error(folder + ": a run of suite '" + runs.back().suite + "', not of '" +
                  runs[0].suite + "' with the same sets: runs of one suite only");
    }
  }
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return runs[a].mean_median < runs[b].mean_median;
  });
  std::ostringstream m;
  m << "# " << title << "\n\nsuite `" << runs[0].suite << "`; median / p95 total error in degrees "
    << "per set, failed cases in brackets; ranked by the mean of the medians.\n\n| rank | "
       "calibrator |";
  for (const std::string& s : runs[0].sets) m << " " << s << " |";
  m << " mean of medians |\n|---|---|";
  for (std::size_t s = 0; s < runs[0].sets.size(); ++s) m << "---|";
  m << "---|\n| | *initial* |";
  for (std::size_t s = 0; s < runs[0].sets.size(); ++s)
    m << " " << FormatFixed(runs[0].initial[s], 2) << " |";
  m << " |\n";
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Run& r = runs[order[k]];
    m << "| " << k + 1 << " | " << r.label << " |";
    for (std::size_t s = 0; s < r.sets.size(); ++s) {
      m << " " << FormatFixed(r.median[s], 2) << " / " << FormatFixed(r.p95[s], 2);
      if (r.failures[s] > 0) m << " (" << r.failures[s] << " of " << r.cases[s] << ")";
      m << " |";
    }
    m << " **" << FormatFixed(r.mean_median, 2) << "** |\n";
  }
  if (!picture_path.empty()) {
    DrawLeaderboard(runs, picture_path);
    m << "\n![leaderboard](" << fs::path(picture_path).filename().string() << ")\n";
  }
  return m.str();
}

}  // namespace radcam::eval
