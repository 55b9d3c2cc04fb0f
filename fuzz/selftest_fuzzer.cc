// A fuzz target with a planted bug, for the test of ./run fuzz itself
// (tests/fuzz/run_fuzz_test.sh): with RADCAM_FUZZ_SELFTEST_BUG=1 in the environment, an input
// starting with "boom" reads one byte past its buffer (AddressSanitizer reports it); without it
// the target is clean. ./run fuzz runs it only when it is named.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool planted = std::getenv("RADCAM_FUZZ_SELFTEST_BUG") != nullptr;
  std::vector<std::uint8_t> copy(data, data + size);
  if (planted && size >= 4 && std::memcmp(copy.data(), "boom", 4) == 0) {
    volatile std::uint8_t past = copy.data()[size];
    (void)past;
  }
  return 0;
}
