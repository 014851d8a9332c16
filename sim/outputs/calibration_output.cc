// "calibration": the true and the perturbed calibration, as visim JSON, as Kalibr YAML
// (`imu.yaml`, `camchain-imucam.yaml`) and as OpenVINS's chain files (`kalibr_imu_chain.yaml`,
// `kalibr_imucam_chain.yaml`), in `calibration/`. Without perturbation both are equal. The YAML
// texts are made when the sink opens, so a lens no format can name fails the run before it starts.

#include <memory>
#include <utility>
#include <vector>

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
  bool openvins = true;
  template <typename V>
  void Fields(V& v) {
    v("kalibr", kalibr, Field().Doc("also write Kalibr imu.yaml / camchain-imucam.yaml"));
    v("openvins", openvins,
      Field().Doc("also write OpenVINS kalibr_imu_chain.yaml / kalibr_imucam_chain.yaml (an "
                  "error for a lens OpenVINS has no model for)"));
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
    dir_ = context.dir + "/calibration";
    for (const auto& [name, calibration] :
         {std::pair<std::string, const nlohmann::json*>{"true", &context.calibration_true},
          {"perturbed", &context.calibration_perturbed}}) {
      VISIM_RETURN_IF_ERROR(AddFiles(name, *calibration));
    }
    return absl::OkStatus();
  }

  // Nothing per event: the files are known at Open.
  std::vector<EventSink*> Parts() override { return {}; }

  absl::Status Close(nlohmann::json* summary) override {
    VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir_));
    for (const auto& [name, text] : files_) {
      VISIM_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(dir_, "/", name), text));
    }
    (*summary)["calibration"] = {{"folder", "calibration"}};
    return absl::OkStatus();
  }

 private:
  // The files of one calibration ("true" or "perturbed"); YAML names get "_perturbed".
  absl::Status AddFiles(const std::string& name, const nlohmann::json& calibration) {
    files_.emplace_back(name + ".json", calibration.dump(2) + "\n");
    const std::string suffix = name == "true" ? ".yaml" : "_perturbed.yaml";
    const bool imu = calibration.contains("imu"), cameras = calibration.contains("cameras");
    if (params_.kalibr && imu)
      files_.emplace_back("imu" + suffix, KalibrImuYaml(calibration["imu"]));
    if (params_.kalibr && cameras) {
      VISIM_RETURN_IF_ERROR(AddCameraChain("camchain-imucam" + suffix,
                                           KalibrCamchainYaml(calibration["cameras"]), "kalibr",
                                           "Kalibr's"));
    }
    if (params_.openvins && imu) {
      files_.emplace_back("kalibr_imu_chain" + suffix, OpenVinsImuChainYaml(calibration["imu"]));
    }
    if (params_.openvins && cameras) {
      VISIM_RETURN_IF_ERROR(AddCameraChain("kalibr_imucam_chain" + suffix,
                                           OpenVinsImucamChainYaml(calibration["cameras"]),
                                           "openvins", "OpenVINS's"));
    }
    return absl::OkStatus();
  }

  // A camera chain file of one format, or the error that stops it (a lens the format cannot
  // name), with the switch (`key`) that leaves that format's files out.
  absl::Status AddCameraChain(const std::string& file, absl::StatusOr<std::string> text,
                              const char* key, const char* whose) {
    if (!text.ok()) {
      return absl::Status(text.status().code(),
                          absl::StrCat("calibration output: ", text.status().message(), " (set \"",
                                       key, "\": false to skip ", whose, " files)"));
    }
    files_.emplace_back(file, *std::move(text));
    return absl::OkStatus();
  }

  Params params_;
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;  // name, text
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(
    visim::OutputSink, visim::CalibrationOutput, "calibration",
    "true and perturbed calibration as JSON, Kalibr YAML and OpenVINS chain YAML");
