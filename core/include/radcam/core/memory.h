#pragma once

namespace radcam {

// Makes glibc keep freed memory for reuse instead of returning large blocks to the kernel. A
// process that allocates the same large buffers anew in a loop (libtorch's activations per batch;
// the renderer's read-back, images and PNG buffers per frame, megabytes each) otherwise page-faults
// them back in every time: training ran 3x slower, generation at 1920x1200 1.3x. Process-wide;
// call once, before the loop.
void KeepFreedMemoryForReuse();

}  // namespace radcam
