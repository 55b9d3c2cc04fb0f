#pragma once

// How the network computes, not what: every setting runs the same function (bf16 within its
// rounding) and loads the same checkpoints, so a model trained under one runs under any other.
// No torch here: the options live in train.yaml beside the training options.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "radcam/core/validator.h"

namespace radcam::train {

enum class Precision {
  kAuto,      // bf16 where the CPU computes it natively (AVX512-BF16 or AMX), fp32 elsewhere
  kFloat32,   // everything in fp32
  kBFloat16,  // convolutions and linear layers in bf16 (CPU autocast, oneDNN's bf16 / AMX
              // kernels); batch-norm statistics, the output layer, weights, optimiser and loss
              // in fp32
};
const std::vector<std::pair<Precision, std::string_view>>& EnumNames(Precision);

struct ComputeOptions {
  // Channels-last (NHWC) activations, oneDNN's grouped convolution for the depthwise layers and
  // batch norm + ReLU6 in one fused pass (training) or folded into the convolutions (inference).
  // false: NCHW, the nine-tap depthwise loop and separate BatchNorm2d and Hardtanh modules, the
  // paths radcam ran before; kept as the reference the fast paths are tested against.
  bool fast_paths = true;
  // auto by the evidence of bench/precision: on a CPU with AMX, bf16 trained 1.6x faster to the
  // same validation error as fp32 (within fp32's run-to-run spread); without native bf16,
  // oneDNN emulates it and it would be slower.
  Precision precision = Precision::kAuto;

  template <class A>
  void Serialize(A* a) {
    a->Visit("fast_paths", &fast_paths);
    a->Visit("precision", &precision);
  }
  // Messages name "compute.KEY" and the value.
  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;
  // kAuto decided for this machine (fp32 on the reference paths).
  Precision ResolvedPrecision() const;
  // For the training log: the paths and the precision they compute in, and why on this CPU,
  // e.g. "fast paths, fp32 (auto: this CPU has no native bf16)". A bf16 chosen where the CPU
  // only emulates it is said to be slower, since nothing else would tell a user why.
  std::string Describe() const;
};

// Torch threads for "0: all cores": the cores left idle by other work, measured over `window_s`
// seconds from /proc/stat, at least 1 (all cores where /proc/stat cannot be read). Beside one
// busy process on 2 cores, 2 threads trained 6x slower than 1 (bench/train): every parallel
// region waits at its barrier for the thread the other process has preempted.
int IdleCores(double window_s = 0.3);

// Whether this CPU has bf16 arithmetic (the avx512_bf16 or amx_bf16 flags of /proc/cpuinfo).
bool CpuHasNativeBf16();

}  // namespace radcam::train
