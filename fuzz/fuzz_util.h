#pragma once

// Shared by the fuzz targets (fuzz/*_fuzzer.cc): a scratch folder per process, small valid
// fixtures written once, and the checks every target makes. A target returns normally for
// accepted input and for radcam::Error (the expected outcome for bad input); anything else is a
// finding: another exception escapes to libFuzzer (or the replay test), and a broken invariant
// calls Finding(), which aborts.

#include <cstddef>
#include <cstdint>
#include <string>

#include "radcam/core/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace radcam::fuzz {

// A folder of this process, removed at exit (under /dev/shm when there is one).
const std::string& ScratchDir();

void WriteFile(const std::string& path, const std::string& bytes);

// The fuzzer's bytes; the first byte when it selects what the rest is (0 when empty).
std::string Bytes(const std::uint8_t* data, std::size_t size);
unsigned Selector(const std::uint8_t* data, std::size_t size);
std::string Rest(const std::uint8_t* data, std::size_t size);

// A uniform 8-bit BGR PNG image.
void WriteImageFixture(const std::string& path, int width, int height);

// A valid synthetic dataset of two frames ("000000", "000001"), each with an image, radar and
// truth, written once into `folder` (relative paths below it are the fuzzed files).
void WriteDatasetFixture(const std::string& folder);

// Opens the dataset and reads every frame's image, radar and truth. Errors of one frame do not
// stop the others; returns how many frames read without error (-1 when opening failed).
int ReadEveryFrame(const std::string& folder);

// The dataset targets: `relative` (e.g. "frames.csv") of this process's dataset fixture,
// written once, replaced by `bytes`, then every frame read.
void FuzzDatasetFile(const std::string& relative, const std::string& bytes);

// An invariant does not hold: prints the message and aborts (a libFuzzer crash).
[[noreturn]] void Finding(const std::string& message);

}  // namespace radcam::fuzz
