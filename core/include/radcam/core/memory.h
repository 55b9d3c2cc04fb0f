#pragma once

namespace radcam {

// Makes glibc keep freed memory for reuse instead of returning large blocks to the kernel. A
// process that allocates the same large buffers anew in a loop (libtorch's activations per batch;
// the renderer's read-back, images and PNG buffers per frame, megabytes each) otherwise page-faults
// them back in every time: training ran 3x slower, generation at 1920x1200 1.3x. Process-wide;
// call once, before the loop.
void KeepFreedMemoryForReuse();

// Lets no more malloc arenas be made than there are cores (glibc makes up to eight per core). A
// process that starts a thread per item (the generator encodes each frame's image on one) gives
// each thread's freed megabytes to the arena it happened to get, and keeps them there: an
// ego-nuscenes run at 1600x900 peaked at 760 MB instead of 470 MB, no faster. Process-wide.
void LimitMallocArenasToCores();

}  // namespace radcam
