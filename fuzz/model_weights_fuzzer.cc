// A model's weight files (train/src/network.cc): a shipped model's half-precision .f16.pt and a
// training checkpoint .pt, both read through libtorch's archive loader. The first byte picks the
// reader, the rest is the file. A bad file must end in radcam::Error naming it; any other
// exception (a torch error that escaped unnamed) or a crash is a finding. libtorch itself is not
// instrumented: coverage guides the fuzzer through radcam's side only (docs/hardening.md).

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/train/network.h"

namespace {

// The default network (what every shipped model is), built once: loading overwrites its tensors.
radcam::train::CalibNet& Net() {
  static radcam::train::CalibNet* net = [] {
    torch::set_num_threads(1);
    return new radcam::train::CalibNet(radcam::train::NetworkOptions{});
  }();
  return *net;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  if (size < 1) return 0;
  const bool half = data[0] % 2 == 0;
  // A file without a path on disk: the loaders take a path, /proc/self/fd/N is one.
  const int fd = memfd_create("weights", 0);
  if (fd < 0) fuzz::Finding("memfd_create failed");
  std::size_t written = 0;
  while (written + 1 < size) {
    const ssize_t n = write(fd, data + 1 + written, size - 1 - written);
    if (n <= 0) fuzz::Finding("cannot write the input");
    written += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    if (half) {
      train::LoadHalfPrecision(Net(), path);
    } else {
      train::LoadCheckpoint(Net(), path);
    }
  } catch (const Error& e) {
    if (std::string(e.what()).rfind(path, 0) != 0)
      fuzz::Finding("an error that does not name the file");
  }
  close(fd);
  return 0;
}
