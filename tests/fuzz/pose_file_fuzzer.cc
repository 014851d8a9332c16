// libFuzzer target: the TUM and EuRoC pose-file readers must return a Status for any file
// content, never crash or read out of bounds.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "tests/fuzz/temp_name.h"
#include "trajectory/pose_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = FixedLengthTempName("visim_pose_fuzz_") + ".txt";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  (void)visim::ReadTumPoseFile(path);
  (void)visim::ReadEurocPoseFile(path);
  return 0;
}
