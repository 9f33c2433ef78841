#include "ofnav/train/kernels.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace ofnav::train {

bool cpuRunsPinnedKernels() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;  // the pinned kernels are x86-64's
#endif
}

bool kernelsArePinned() {
  for (const PinnedKernel& k : kPinnedKernels) {
    const char* now = std::getenv(k.variable);
    if (now == nullptr || std::strcmp(now, k.value) != 0) return false;
  }
  return true;
}

void pinKernelsAndReexec(char** argv, std::string& why) {
  why.clear();
  if (kernelsArePinned()) return;
  if (!cpuRunsPinnedKernels()) {
    why =
        "this CPU lacks AVX2 or FMA, so it runs its own kernels: the model will differ from one "
        "trained elsewhere";
    return;
  }
  // A value the user set is replaced, and said so: it would make the model this machine's own.
  for (const PinnedKernel& k : kPinnedKernels) {
    const char* now = std::getenv(k.variable);
    if (now != nullptr && std::strcmp(now, k.value) != 0) {
      std::fprintf(stderr, "ofnav: training pins %s=%s (it was %s) for a reproducible model\n",
                   k.variable, k.value, now);
    }
    setenv(k.variable, k.value, 1);
  }
  std::fflush(stderr);
  execv("/proc/self/exe", argv);
  why = std::string("re-executing with the pinned kernels failed (") + std::strerror(errno) +
        "), so this run uses the kernels the libraries chose";
}

}  // namespace ofnav::train
