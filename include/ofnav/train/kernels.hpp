// The numerical kernels `ofnav train` runs on, pinned so that a seed gives the same model on any
// x86-64 machine with AVX2 and FMA (docs/neural_ofmpc.md, "Reproducible training").
//
// The learning loop is DAgger-style: the policy drives the next episode, so a last-bit difference
// in one matrix product becomes another dataset and another policy. libtorch's ATen and OpenBLAS
// pick their kernels by the CPU they find: OpenBLAS's core type (Haswell, Zen and SkylakeX kernels
// differ), and ATen's CPU capability (default, AVX2 and AVX-512 kernels each differ). Both read
// their choice from the environment once, when they load, so `ofnav train` sets these variables
// and re-executes itself before either library is used.
//
// This header does not include torch.
#pragma once

#include <string>

namespace ofnav::train {

struct PinnedKernel {
  const char* variable;
  const char* value;
};

/// The environment of a reproducible training run. Haswell and AVX2 are the kernels every
/// x86-64-v3 CPU (AVX2 and FMA: Intel since 2013, AMD since 2015) runs, and the ones the shipped
/// model was trained with; one thread, as the trainer always runs.
inline constexpr PinnedKernel kPinnedKernels[] = {
    {"OPENBLAS_CORETYPE", "Haswell"},
    {"ATEN_CPU_CAPABILITY", "avx2"},
    {"OPENBLAS_NUM_THREADS", "1"},
    {"OMP_NUM_THREADS", "1"},
};

/// True when this CPU runs the pinned kernels (AVX2 and FMA).
bool cpuRunsPinnedKernels();

/// True when every kPinnedKernels variable has its value in this process's environment.
bool kernelsArePinned();

/// What this process trains on, for a model's provenance: ATen's CPU capability and OpenBLAS's
/// core type as the libraries report them, their versions, and the CPU's model name and vector
/// extensions, e.g. "ATen AVX2, OpenBLAS Haswell (0.3.21), libtorch 1.13.0; CPU: AMD EPYC
/// (avx2 fma avx512f)". Defined with the trainer (it asks libtorch).
std::string kernelReport();

/// Sets kPinnedKernels in the environment and re-executes this program (/proc/self/exe) with
/// `argv`, unless they are set already or the CPU cannot run them. Returns only when it did not
/// re-execute, with the reason in `why` (empty when the kernels were already pinned). Call it
/// first thing in main(), before anything touches libtorch or OpenBLAS.
void pinKernelsAndReexec(char** argv, std::string& why);

}  // namespace ofnav::train
