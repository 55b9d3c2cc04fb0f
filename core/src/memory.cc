#include "radcam/core/memory.h"

#include <malloc.h>

#include <algorithm>
#include <thread>

namespace radcam {

void KeepFreedMemoryForReuse() {
  mallopt(M_MMAP_MAX, 0);              // large blocks from the heap, not fresh mappings
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // do not give freed heap back to the kernel
  mallopt(M_TOP_PAD, 256 << 20);       // grow the heap in large steps
}

void LimitMallocArenasToCores() {
  mallopt(M_ARENA_MAX, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

}  // namespace radcam
