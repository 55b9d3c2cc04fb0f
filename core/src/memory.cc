#include "radcam/core/memory.h"

#include <malloc.h>

namespace radcam {

void KeepFreedMemoryForReuse() {
  mallopt(M_MMAP_MAX, 0);              // large blocks from the heap, not fresh mappings
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // do not give freed heap back to the kernel
  mallopt(M_TOP_PAD, 256 << 20);       // grow the heap in large steps
}

}  // namespace radcam
