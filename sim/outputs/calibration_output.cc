// "calibration": the true and the perturbed calibration, as visim JSON and as Kalibr YAML
// (`imu.yaml`, `camchain-imucam.yaml`), in `calibration/`. Without perturbation both are equal.

#include <memory>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "io/atomic_file.h"
#include "plugins/registry.h"
#include "sim/output_sink.h"
#include "sim/outputs/sensor_yaml.h"

namespace visim {
namespace {

struct CalibrationParams {
  bool kalibr = true;
  template <typename V>
  void Fields(V& v) {
    v("kalibr", kalibr, Field().Doc("also write Kalibr imu.yaml / camchain-imucam.yaml"));
  }
};

class CalibrationOutput : public OutputSink {
 public:
  using Params = CalibrationParams;
  static absl::StatusOr<std::unique_ptr<CalibrationOutput>> Create(const Params& params) {
    return std::make_unique<CalibrationOutput>(params);
  }
  explicit CalibrationOutput(const Params& params) : params_(params) {}

  absl::Status Open(const OutputContext& context) override {
    context_ = context;
    return absl::OkStatus();
  }

  absl::Status Close(nlohmann::json* summary) override {
    const std::string dir = context_.dir + "/calibration";
    VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir));
    for (const auto& [name, calibration] :
         {std::pair<const char*, const nlohmann::json*>{"true", &context_.calibration_true},
          std::pair<const char*, const nlohmann::json*>{"perturbed",
                                                        &context_.calibration_perturbed}}) {
      VISIM_RETURN_IF_ERROR(
          WriteFileAtomically(absl::StrCat(dir, "/", name, ".json"), calibration->dump(2) + "\n"));
      if (!params_.kalibr) continue;
      const std::string suffix = std::string(name) == "true" ? "" : "_perturbed";
      if (calibration->contains("imu")) {
        VISIM_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(dir, "/imu", suffix, ".yaml"),
                                                  KalibrImuYaml((*calibration)["imu"])));
      }
      if (calibration->contains("cameras")) {
        VISIM_RETURN_IF_ERROR(
            WriteFileAtomically(absl::StrCat(dir, "/camchain-imucam", suffix, ".yaml"),
                                KalibrCamchainYaml((*calibration)["cameras"])));
      }
    }
    (*summary)["calibration"] = {{"folder", "calibration"}};
    return absl::OkStatus();
  }

 private:
  Params params_;
  OutputContext context_;
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::OutputSink, visim::CalibrationOutput, "calibration",
                      "true and perturbed calibration as JSON and Kalibr YAML");
