#ifndef VISIM_TESTS_PLUGINS_FAULTY_PLUGINS_H_
#define VISIM_TESTS_PLUGINS_FAULTY_PLUGINS_H_

// User plugins that fail in each way a user's code can, for the tests of how the tools report
// it (tests/simulate_tool_test.cc). Each is a plugin library of its own (tests/BUILD), as a user
// would load one with --plugin: the registration files pick the names.

#include <memory>
#include <stdexcept>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "noise/noise_process.h"
#include "plugins/params.h"
#include "sim/output_sink.h"

namespace visim::testing {

struct FaultyParams {
  // none, create_error, create_throws, create_null, run_throws (per sample or event), and for an
  // output close_error.
  std::string fault = "none";
  template <typename V>
  void Fields(V& v) {
    v("fault", fault,
      Field().OneOf(
          {"none", "create_error", "create_throws", "create_null", "run_throws", "close_error"}));
  }
};

// What Create returns for `fault`: the error, the throw or the null pointer, else a plugin.
template <typename Plugin>
absl::StatusOr<std::unique_ptr<Plugin>> CreateFaulty(const FaultyParams& params) {
  if (params.fault == "create_error") return absl::InvalidArgumentError("amplitude too big");
  if (params.fault == "create_throws") throw std::runtime_error("bad_alloc of the user's own");
  if (params.fault == "create_null") return std::unique_ptr<Plugin>();
  return std::make_unique<Plugin>(params);
}

class FaultyNoise : public NoiseProcess {
 public:
  using Params = FaultyParams;
  static absl::StatusOr<std::unique_ptr<FaultyNoise>> Create(const Params& params) {
    return CreateFaulty<FaultyNoise>(params);
  }
  explicit FaultyNoise(const Params& params) : params_(params) {}
  void Start(double, RandomStream*) override {}
  void AddToSample(RandomStream*, Eigen::Vector3d*, Eigen::Vector3d*) override {
    if (params_.fault == "run_throws" && ++samples_ == 100) {
      throw std::out_of_range("noise table index 100");
    }
  }

 private:
  Params params_;
  int samples_ = 0;
};

class FaultyOutput : public OutputSink {
 public:
  using Params = FaultyParams;
  static absl::StatusOr<std::unique_ptr<FaultyOutput>> Create(const Params& params) {
    return CreateFaulty<FaultyOutput>(params);
  }
  explicit FaultyOutput(const Params& params) : params_(params) {}
  absl::Status Open(const OutputContext&) override { return absl::OkStatus(); }
  void OnImu(const ImuSample&) override {
    if (params_.fault == "run_throws" && ++samples_ == 100) {
      throw std::runtime_error("output buffer overrun");
    }
  }
  absl::Status Close(nlohmann::json*) override {
    if (params_.fault == "close_error") return absl::DataLossError("disk on fire");
    return absl::OkStatus();
  }

 private:
  Params params_;
  int samples_ = 0;
};

}  // namespace visim::testing

#endif  // VISIM_TESTS_PLUGINS_FAULTY_PLUGINS_H_
