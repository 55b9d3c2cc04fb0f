// Torch-free, so the config fuzzer (fuzz/train_config_fuzzer.cc) links it without libtorch.
#include "radcam/train/compute.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

namespace radcam::train {

bool ComputeOptions::IsValid(std::string* why) const {
  const Validator v("compute.");
  Validate(v);
  return v.Report(why);
}

void ComputeOptions::Validate(const Validator& v) const {
  if (precision == Precision::kBFloat16 && !fast_paths) {
    v.Fail("precision",
           " bf16 needs " + v.Path("fast_paths") + " true (ATen has no bf16 ReLU6 backward)");
  }
}

const std::vector<std::pair<Precision, std::string_view>>& EnumNames(Precision) {
  static const std::vector<std::pair<Precision, std::string_view>> names = {
      {Precision::kAuto, "auto"}, {Precision::kFloat32, "fp32"}, {Precision::kBFloat16, "bf16"}};
  return names;
}

bool CpuHasNativeBf16() {
  static const bool has = [] {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("flags", 0) != 0) continue;
      return line.find(" avx512_bf16") != std::string::npos ||
             line.find(" amx_bf16") != std::string::npos;
    }
    return false;
  }();
  return has;
}

namespace {

// Busy and total jiffies of all CPUs together (the first line of /proc/stat); false if unread.
bool CpuTimes(double* busy, double* total) {
  std::ifstream in("/proc/stat");
  std::string cpu;
  double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  if (!(in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal) ||
      cpu != "cpu")
    return false;
  *busy = user + nice + system + irq + softirq + steal;
  *total = *busy + idle + iowait;
  return true;
}

}  // namespace

int IdleCores(double window_s) {
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  double busy0 = 0, total0 = 0, busy1 = 0, total1 = 0;
  if (!CpuTimes(&busy0, &total0)) return cores;
  std::this_thread::sleep_for(std::chrono::duration<double>(window_s));
  if (!CpuTimes(&busy1, &total1) || total1 <= total0) return cores;
  const double busy_cores = cores * (busy1 - busy0) / (total1 - total0);
  return std::clamp(static_cast<int>(std::floor(cores - busy_cores + 0.5)), 1, cores);
}

Precision ComputeOptions::ResolvedPrecision() const {
  if (precision != Precision::kAuto) return precision;
  return fast_paths && CpuHasNativeBf16() ? Precision::kBFloat16 : Precision::kFloat32;
}

std::string ComputeOptions::Describe() const {
  std::string s = fast_paths ? "fast paths, " : "reference paths, ";
  s += ResolvedPrecision() == Precision::kBFloat16 ? "bf16" : "fp32";
  const bool native = CpuHasNativeBf16();
  if (precision == Precision::kAuto) {
    s += !fast_paths ? " (auto: bf16 needs the fast paths)"
         : native    ? " (auto: this CPU computes bf16 natively)"
                     : " (auto: this CPU has no native bf16)";
  } else if (precision == Precision::kBFloat16 && !native) {
    s += " (this CPU has no native bf16: oneDNN emulates it, slower than fp32; auto would take "
         "fp32)";
  }
  return s;
}

}  // namespace radcam::train
