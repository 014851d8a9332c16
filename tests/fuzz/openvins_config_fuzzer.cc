// libFuzzer target: the OpenVINS importer must return a Status for any estimator config and
// Kalibr chain files, never crash, abort in OpenCV or read out of bounds. One input holds the
// three files, separated by lines "----": estimator_config.yaml, kalibr_imu_chain.yaml,
// kalibr_imucam_chain.yaml (a missing part is an empty file).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "importers/openvins_config.h"
#include "tests/fuzz/temp_name.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = FixedLengthTempName("visim_openvins_fuzz_");
  std::filesystem::create_directories(dir);
  const std::string text(reinterpret_cast<const char*>(data), size);
  const char* names[] = {"estimator_config.yaml", "kalibr_imu_chain.yaml",
                         "kalibr_imucam_chain.yaml"};
  size_t begin = 0;
  for (const char* name : names) {
    size_t end = text.find("\n----\n", begin);
    if (end == std::string::npos) end = text.size();
    std::ofstream(dir + "/" + name, std::ios::binary)
        << (begin < text.size() ? text.substr(begin, end - begin) : std::string());
    begin = end == text.size() ? end : end + 6;
  }
  (void)visim::ReadOpenVinsConfig(dir + "/estimator_config.yaml");
  return 0;
}
