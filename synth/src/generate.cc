#include "radcam/synth/generate.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <future>
#include <mutex>
#include <thread>

#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/memory.h"

namespace radcam::synth {
namespace {

namespace fs = std::filesystem;

using Clock = std::chrono::steady_clock;

// Finished frames wait here while the next one is simulated and rendered. Each frame's image is
// encoded on a thread of its own as it arrives (a 1920x1200 PNG takes longer than rendering a
// station's frame), one thread writes the frames in order.
class FrameSink {
 public:
  FrameSink(DatasetWriter* writer, std::string extension)
      : writer_(writer), extension_(std::move(extension)), thread_([this] { Loop(); }) {}
  ~FrameSink() { Close(); }

  void Push(SynthFrame frame) {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [this] { return queue_.size() < 4 || failure_; });
    Rethrow();
    const std::string where = writer_->folder() + "/images/" + frame.entry.id + "." + extension_;
    std::future<std::string> bytes =
        std::async(std::launch::async, [image = frame.image, extension = extension_, where] {
          return DatasetWriter::EncodeImage(image, extension, where);
        });
    queue_.push_back({std::move(frame), std::move(bytes)});
    ready_.notify_one();
  }
  // Waits for every pushed frame.
  void Close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
      ready_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
  }
  // Rethrows a write failure.
  void Rethrow() {
    if (failure_) std::rethrow_exception(failure_);
  }
  double write_s() const { return write_s_; }

 private:
  void Loop() {
    while (true) {
      Pending p;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;
        p = std::move(queue_.front());
        queue_.pop_front();
        space_.notify_one();
      }
      try {
        const auto t0 = Clock::now();
        const SynthFrame& f = p.frame;
        writer_->WriteEncodedFrame(f.entry, p.bytes.get(), f.radar, &f.truth, extension_);
        write_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        failure_ = std::current_exception();
        queue_.clear();
        space_.notify_all();
        return;
      }
    }
  }

  struct Pending {
    SynthFrame frame;
    std::future<std::string> bytes;  // the image's file
  };
  DatasetWriter* writer_;
  std::string extension_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Pending> queue_;
  bool closing_ = false;
  std::exception_ptr failure_;
  double write_s_ = 0;  // written by the sink thread only; read after Close() joined it
  std::thread thread_;
};

std::string Hex(std::uint64_t v) {
  char buffer[20];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

// The job's identity: the resolved first episode (which holds the seed and every override),
// the shard, the image format and what the generator makes of them.
std::string Fingerprint(const Scenario& first, const GenerateOptions& o) {
  return Hex(HashText(ToYaml(first) + "|" + std::to_string(o.shard.index) + "/" +
                      std::to_string(o.shard.count) + "|" + o.image_format + "|" +
                      std::to_string(kGeneratorVersion)));
}

// A dataset begun by an older radcam whose scenario schema has gained keys since has another
// fingerprint, yet it is the same job when every episode it stored, read again by today's
// radcam (the new keys at their defaults), is today's episode and the generator is the same:
// then its fingerprint is kept and the run continues it. Empty when it is another job.
std::string SameJobUnderNewerSchema(const std::string& out, const ScenarioFile& file,
                                    const DatasetInfo& today) {
  if (!fs::exists(fs::path(out) / "dataset.yaml")) return "";
  const DatasetInfo stored = ReadDatasetInfo(out);
  if (stored.fingerprint == today.fingerprint || stored.rigs.empty() ||
      stored.generator_version != kGeneratorVersion || stored.shard_index != today.shard_index ||
      stored.shard_count != today.shard_count) {
    return "";
  }
  for (const RigRecord& rig : stored.rigs) {
    try {
      const Scenario then =
          ScenarioFile::FromString(rig.scenario_yaml, out + "/dataset.yaml").Episode(rig.episode);
      if (ToYaml(then) != ToYaml(file.Episode(rig.episode))) return "";
    } catch (const Error&) {
      return "";  // a key today's radcam no longer reads, or an episode it no longer has
    }
  }
  return stored.fingerprint;
}

}  // namespace

std::vector<WorkItem> PlanShard(int episodes, int frames, const Shard& shard) {
  const int windows = std::max(1, (shard.count + episodes - 1) / episodes);
  std::vector<WorkItem> items;
  for (int e = 0; e < episodes; ++e) {
    for (int w = 0; w < windows; ++w) {
      const int begin = frames * w / windows, end = frames * (w + 1) / windows;
      const int k = e * windows + w;
      if (end > begin && k % shard.count == shard.index) items.push_back({e, begin, end - begin});
    }
  }
  return items;
}

GenerateSummary Generate(const ScenarioFile& file, const std::string& out, const GenerateOptions& o,
                         const GenerateHooks& hooks) {
  if (o.image_format != "png" && o.image_format != "jpg") {
    throw Error("--image-format must be png or jpg, got '" + o.image_format + "'");
  }
  // Every frame allocates its read-back, images and PNG buffer anew (megabytes at full size).
  KeepFreedMemoryForReuse();
  LimitMallocArenasToCores();  // each frame's image is encoded on a thread of its own
  const Scenario first = file.Episode(0);
  const std::vector<WorkItem> items =
      PlanShard(first.sampling.episodes, first.sampling.frames_per_episode, o.shard);
  GenerateSummary summary;
  for (const WorkItem& it : items) summary.total += it.frames;

  DatasetInfo info;
  info.source = DatasetSource::kSynthetic;
  info.name = first.name;
  info.description = first.description;
  info.seed = first.sampling.seed;
  info.shard_index = o.shard.index;
  info.shard_count = o.shard.count;
  info.generator_version = kGeneratorVersion;
  info.generator = o.generator;
  info.moving_rig = first.ego.enabled;
  info.fingerprint = Fingerprint(first, o);
  const std::string continued = SameJobUnderNewerSchema(out, file, info);
  if (!continued.empty()) {
    std::fprintf(stderr,
                 "generate: %s was begun by an older radcam; its episodes read by this one are "
                 "the same: continuing it\n",
                 out.c_str());
    info.fingerprint = continued;
  }
  DatasetWriter writer(out, info);
  summary.already = static_cast<long>(writer.frame_count());

  FrameSink sink(&writer, o.image_format);
  long done = 0, skipped = 0;
  auto progress = [&] {
    if (hooks.progress) hooks.progress(done, skipped);
  };
  auto stop = [&] { return hooks.stop && hooks.stop(); };
  for (const WorkItem& item : items) {
    const Scenario s = file.Episode(item.episode);
    writer.PutRig(RigFor(s));
    bool all_done = true;
    for (int f = item.first_frame; f < item.first_frame + item.frames; ++f) {
      all_done = all_done && writer.HasFrame(FrameId(s.episode, f));
    }
    if (all_done) {
      done += item.frames;
      skipped += item.frames;
      progress();
      continue;
    }
    EpisodeGenerator episode(s, item.first_frame, item.frames);
    // Two frames render at once (EpisodeGenerator::MakeAsync) and a third waits, so that a
    // renderer never idles while this thread advances; they are written in order.
    std::deque<std::future<SynthFrame>> rendering;
    auto collect = [&] {
      sink.Push(rendering.front().get());
      rendering.pop_front();
      ++done;
      progress();
    };
    for (int f = 0; f < item.frames; ++f) {
      const std::string id = episode.Advance();
      if (writer.HasFrame(id)) {
        while (!rendering.empty()) collect();
        ++done;
        ++skipped;
        progress();
        continue;
      }
      if (stop()) break;
      rendering.push_back(episode.MakeAsync());
      if (rendering.size() >= 3) collect();
    }
    while (!rendering.empty()) collect();
    const StageTimes& t = episode.times();
    summary.times.sim_s += t.sim_s;
    summary.times.render_s += t.render_s;
    summary.times.radar_s += t.radar_s;
    summary.times.frames += t.frames;
    if (stop()) break;
  }
  sink.Close();
  sink.Rethrow();
  summary.stopped = stop();
  summary.write_s = sink.write_s();
  summary.in_all = static_cast<long>(writer.frame_count());
  return summary;
}

}  // namespace radcam::synth
