#pragma once

#include <string>

namespace radcam::train {

// A weight file is a zip archive of uncompressed records whose pickles libtorch unpickles; its
// unpickler reserves whatever length a string opcode states before it reads, and its zip reader
// allocates what an entry's header states: a crafted 1.6 kB file made it allocate 1.9 GB (fuzz
// finding F7, docs/hardening.md). This checks every size the archive states against the bytes
// it holds, before libtorch sees the file. Throws radcam::Error naming the file, the record, the
// byte offset and the value; silent on anything else (libtorch then decides).
void CheckWeightsArchive(const std::string& path);

}  // namespace radcam::train
