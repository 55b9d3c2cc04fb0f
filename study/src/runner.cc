#include "radcam/study/runner.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/folder_lock.h"
#include "radcam/core/format.h"

extern char** environ;

namespace radcam::study {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The command line as a shell would take it back.
std::string Quoted(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    const bool plain = !a.empty() && a.find_first_of(" '\"$\\{}[];*?&|<>()") == std::string::npos;
    s += (s.empty() ? "" : " ") + (plain ? a : "'" + a + "'");
  }
  return s;
}

// Runs radcam with `args`; throws when it does not exit 0, naming the step and its command.
void Spawn(const std::string& radcam, const std::string& title, const std::string& plan,
           std::vector<std::string> args) {
  args.insert(args.begin(), "radcam");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, radcam.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) throw Error(title + ": cannot start " + radcam + ": " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error(title + ": waitpid failed: " + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string how = WIFSIGNALED(status)
                              ? "was stopped by signal " + std::to_string(WTERMSIG(status))
                              : "failed with exit code " + std::to_string(WEXITSTATUS(status));
  throw Error(title + " " + how + " (the step was: " + Quoted(args) + "); run " + plan +
              " again to continue from this step");
}

std::string ReadAll(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read " + what);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Excerpt(const IndexPart& part) {
  std::istringstream in(ReadAll(part.excerpt, "the file the plan's index quotes"));
  std::string line, out;
  while (std::getline(in, line)) {
    bool keep = part.prefixes.empty();
    for (const std::string& p : part.prefixes) keep = keep || line.rfind(p, 0) == 0;
    if (keep) out += line + "\n";
  }
  return "```\n" + out + "```\n";
}

std::string Timings(const std::vector<StepRun>& steps) {
  std::string t = "| step | wall time, s |\n|---|---|\n";
  for (const StepRun& s : steps) {
    t += "| " + s.title + " | " +
         (s.skipped ? std::string("done before") : FormatNumber(std::round(s.seconds))) + " |\n";
  }
  return t;
}

// The text with every $[FILE:key.path] replaced by that value of the JSON or YAML file.
std::string WithValues(const std::string& text, const std::string& where) {
  std::string out;
  std::size_t from = 0;
  for (std::size_t at = text.find("$["); at != std::string::npos; at = text.find("$[", from)) {
    const std::size_t close = text.find(']', at);
    const std::size_t colon = close == std::string::npos ? close : text.rfind(':', close);
    if (close == std::string::npos || colon == std::string::npos || colon < at + 2) {
      throw Error(where + ": '" + text.substr(at, 40) + "' is not a $[FILE:key.path] value");
    }
    const std::string file = text.substr(at + 2, colon - at - 2);
    const std::string key = text.substr(colon + 1, close - colon - 1);
    const std::optional<std::string> value = ConfigDocument::FromFile(file).ScalarAt(key);
    if (!value) throw Error(where + ": " + file + " has no value at " + key);
    char* end = nullptr;
    const double number = std::strtod(value->c_str(), &end);
    char formatted[32];
    std::snprintf(formatted, sizeof(formatted), number == std::floor(number) ? "%.0f" : "%.2f",
                  number);
    out += text.substr(from, at - from) +
           (!value->empty() && *end == '\0' ? std::string(formatted) : *value);
    from = close + 1;
  }
  return out + text.substr(from);
}

std::string Index(const Plan& plan, const std::vector<StepRun>& steps, std::string* said) {
  std::string index;
  for (std::size_t i = 0; i < plan.index.size(); ++i) {
    const IndexPart& part = plan.index[i];
    const std::string where = "index[" + std::to_string(i) + "]";
    if (!part.say.empty()) {
      *said += WithValues(part.say, where + ".say");
      if (said->back() != '\n') *said += '\n';
    }
    std::string text = !part.include.empty()    ? ReadAll(part.include, "a step's page")
                       : !part.markdown.empty() ? WithValues(part.markdown, where + ".markdown")
                       : !part.say.empty()      ? WithValues(part.say, where + ".say")
                       : !part.excerpt.empty()  ? Excerpt(part)
                                                : Timings(steps);
    if (!text.empty() && text.back() != '\n') text += '\n';
    index += (index.empty() ? "" : "\n") + text;
  }
  if (plan.index.empty()) index = "# " + plan.name + "\n\n" + Timings(steps);
  return index;
}

}  // namespace

std::string RunSummary::Report() const {
  std::string r;
  for (const StepRun& s : steps) {
    r += (s.skipped ? "  done before  " : "  " + FormatNumber(std::round(s.seconds)) + " s  ") +
         s.title + "\n";
  }
  return r + "index: " + index + "\n";
}

RunSummary RunPlan(const Plan& plan, const RunOptions& options) {
  const FolderLock lock(options.out, "radcam study (" + plan.name + ")");
  const fs::path stamps = fs::path(options.out) / ".study";
  fs::create_directories(stamps);
  RunSummary summary;
  const std::size_t n = plan.steps.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PlanStep& step = plan.steps[i];
    char number[32];
    std::snprintf(number, sizeof(number), "%02zu.done", i + 1);
    const fs::path stamp = stamps / number;
    const std::string command = Quoted(step.run) + "\n";
    StepRun run{step.title, 0, false};
    std::error_code ec;
    if (fs::exists(stamp, ec) && ReadAll(stamp.string(), "a step's stamp") == command &&
        (step.creates.empty() || fs::exists(step.creates, ec))) {
      std::fprintf(stderr, "[%s %zu/%zu] %s: done before\n", plan.name.c_str(), i + 1, n,
                   step.title.c_str());
      run.skipped = true;
      summary.steps.push_back(run);
      continue;
    }
    fs::remove(stamp, ec);
    std::fprintf(stderr, "\n[%s %zu/%zu] %s\n", plan.name.c_str(), i + 1, n, step.title.c_str());
    const auto t0 = Clock::now();
    Spawn(options.radcam, "step " + std::to_string(i + 1) + " (" + step.title + ")",
          "radcam study run " + plan.name, step.run);
    run.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    WriteFileAtomically(stamp.string(), command);
    summary.steps.push_back(run);
  }
  summary.index = (fs::path(options.out) / "index.md").string();
  WriteFileAtomically(summary.index, Index(plan, summary.steps, &summary.said));
  return summary;
}

}  // namespace radcam::study
