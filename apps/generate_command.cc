// radcam generate --scenario S --out DIR [--frames N] [--seed S] [--set k=v]... [--shard I/N]
// Simulates, renders and scans each frame of each episode and writes the dataset format; a second
// run into the same folder resumes where the first stopped.

#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "progress.h"
#include "radcam/core/error.h"
#include "radcam/core/folder_lock.h"
#include "radcam/scenarios/scenario.h"
#include "radcam/synth/generate.h"
#include "radcam_version.h"

namespace radcam::apps {
namespace {

std::atomic<int> g_stop_signal{0};
extern "C" void OnStopSignal(int signal) { g_stop_signal = signal; }

// "I/N", or "auto": a Slurm array task (SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT, with
// SLURM_ARRAY_TASK_MIN as the first index) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX,
// with N from --shard-count).
synth::Shard ParseShard(const std::string& text, int shard_count) {
  synth::Shard s;
  if (text.empty()) return s;
  auto env_int = [](const char* name) -> long {
    const char* v = std::getenv(name);
    if (!v) return -1;
    char* end = nullptr;
    const long value = std::strtol(v, &end, 10);
    if (*v == '\0' || *end != '\0' || value < 0) {
      throw Error(std::string("--shard auto: ") + name + "='" + v +
                  "' is not a non-negative integer");
    }
    return value;
  };
  if (text == "auto") {
    const long slurm_id = env_int("SLURM_ARRAY_TASK_ID");
    const long k8s_index = env_int("JOB_COMPLETION_INDEX");
    if (slurm_id >= 0) {
      const long count = env_int("SLURM_ARRAY_TASK_COUNT");
      const long first = std::max(0L, env_int("SLURM_ARRAY_TASK_MIN"));
      if (count <= 0)
        throw Error("--shard auto: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
      s.index = static_cast<int>(slurm_id - first);
      s.count = static_cast<int>(count);
    } else if (k8s_index >= 0) {
      if (shard_count <= 0)
        throw Error(
            "--shard auto: a Kubernetes Indexed Job needs --shard-count N (its completions)");
      s.index = static_cast<int>(k8s_index);
      s.count = shard_count;
    } else {
      throw Error("--shard auto: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set");
    }
  } else {
    const std::size_t slash = text.find('/');
    char* end = nullptr;
    const long i = slash == std::string::npos ? -1 : std::strtol(text.c_str(), &end, 10);
    const bool i_ok = slash != std::string::npos && end == text.c_str() + slash;
    const long n = i_ok ? std::strtol(text.c_str() + slash + 1, &end, 10) : -1;
    if (!i_ok || *end != '\0' || text.size() == slash + 1)
      throw Error("--shard '" + text + "': expected I/N (e.g. 0/4) or auto");
    s.index = static_cast<int>(i);
    s.count = static_cast<int>(n);
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw Error("--shard: index " + std::to_string(s.index) + " is not in [0, " +
                std::to_string(s.count) + ")");
  }
  return s;
}

struct GenerateArgs {
  std::string scenario;
  std::string out;
  int frames = -1;
  std::optional<std::uint64_t> seed;  // unset: the scenario's sampling.seed
  std::vector<std::string> sets;
  std::string shard;
  int shard_count = 0;
  std::string image_format = "png";
};

int Generate(const GenerateArgs& args) {
  ScenarioFile file = ScenarioFile::Open(args.scenario);
  for (const auto& s : args.sets) file.Set(s);
  if (args.seed) file.Set("sampling.seed=" + std::to_string(*args.seed));
  if (args.frames > 0) file.Set("sampling.frames_per_episode=" + std::to_string(args.frames));
  synth::GenerateOptions options;
  options.shard = ParseShard(args.shard, args.shard_count);
  options.image_format = args.image_format;
  std::string command = "radcam " RADCAM_VERSION " generate --scenario " + args.scenario;
  for (const auto& s : args.sets) command += " --set " + s;
  if (args.seed) command += " --seed " + std::to_string(*args.seed);
  if (args.frames > 0) command += " --frames " + std::to_string(args.frames);
  command +=
      " --shard " + std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count);
  options.generator = command;

  const FolderLock lock(args.out, "radcam generate");
  const Scenario first = file.Episode(0);
  long total = 0;
  for (const synth::WorkItem& it : synth::PlanShard(
           first.sampling.episodes, first.sampling.frames_per_episode, options.shard)) {
    total += it.frames;
  }
  Progress progress("generate " + first.name, total, "frames");
  synth::GenerateHooks hooks;
  hooks.progress = [&](long done, long skipped) { progress.Update(done, skipped); };
  hooks.stop = [] { return g_stop_signal != 0; };
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  const synth::GenerateSummary s = synth::Generate(file, args.out, options, hooks);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (s.stopped) {
    std::cerr << "\nradcam: interrupted by signal " << g_stop_signal << " after " << s.in_all
              << " of " << s.total << " frames; run the same command again to continue\n";
    return 128 + g_stop_signal;
  }
  progress.Finish(s.total);
  std::cout << "wrote " << (s.in_all - s.already) << " frames (" << s.in_all << " in all) to "
            << args.out << "\n";
  return 0;
}

}  // namespace

void AddGenerateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd =
      app.add_subcommand("generate", "Simulate, render and scan a scenario into a dataset");
  cmd->add_option("--scenario", args->scenario, "built-in scenario name or YAML file")->required();
  cmd->add_option("--out", args->out, "dataset folder (created; an existing one is resumed)")
      ->required();
  cmd->add_option("--frames", args->frames, "frames per episode (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "seed (default: the scenario's sampling.seed)")
      ->check(kSeed);
  cmd->add_option("--set", args->sets, "override key.path=value (repeatable)");
  cmd->add_option("--shard", args->shard,
                  "I/N: make part I of N (disjoint, deterministic); auto: from Slurm or a "
                  "Kubernetes Indexed Job");
  cmd->add_option("--shard-count", args->shard_count,
                  "N for --shard auto in a Kubernetes Indexed Job")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--image-format", args->image_format, "png (lossless, default) or jpg");
  cmd->callback([args, exit_code] { *exit_code = Generate(*args); });
}

}  // namespace radcam::apps
