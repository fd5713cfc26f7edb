// SPDX-License-Identifier: MIT
// CPU seconds of the whole process (all threads, user + system): the benchmarks report it next
// to wall time, since a shared machine distorts it less.
#pragma once

#include <sys/resource.h>

namespace formwork::bench {

inline double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace formwork::bench
