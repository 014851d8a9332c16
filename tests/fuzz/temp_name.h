#ifndef VISIM_TESTS_FUZZ_TEMP_NAME_H_
#define VISIM_TESTS_FUZZ_TEMP_NAME_H_

// A per-process name below /tmp whose length never changes (the process id zero-padded to
// pid_max's 7 digits). The readers put the path into their messages, and libFuzzer's coverage
// counts loop iterations, so a path whose length varied with the process id steered a fixed-seed
// run towards different inputs from run to run.

#include <unistd.h>

#include <cstdio>
#include <string>

inline std::string FixedLengthTempName(const char* prefix) {
  char name[64];
  std::snprintf(name, sizeof(name), "/tmp/%s%07d", prefix, static_cast<int>(getpid()));
  return name;
}

#endif  // VISIM_TESTS_FUZZ_TEMP_NAME_H_
