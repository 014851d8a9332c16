#include "sim/outputs/sensor_yaml.h"

#include "absl/strings/str_cat.h"
#include "io/text_writer.h"
#include "noise/units.h"

namespace visim {
namespace {

std::string Number(double v) {
  std::string s;
  AppendDouble(&s, v);
  return s;
}

std::string MatrixRows(const nlohmann::json& rows, const char* indent) {
  std::string out;
  for (const auto& row : rows) {
    absl::StrAppend(&out, indent, "- [");
    for (size_t i = 0; i < row.size(); ++i) {
      absl::StrAppend(&out, i ? ", " : "", Number(row[i].get<double>()));
    }
    absl::StrAppend(&out, "]\n");
  }
  return out;
}

// Reads the density keys of one noise process config with the noise library's own key rules
// (other keys of the process are simply not looked at).
template <typename Keys>
double DensityOf(const nlohmann::json& process) {
  Keys keys;
  ConfigErrors errors;
  ParamReader reader(process, "", &errors);
  keys.Fields(reader);
  return keys.Si("", nullptr);
}

}  // namespace

nlohmann::json ChainDensities(const nlohmann::json& chain) {
  double white = 0.0, walk = 0.0;
  for (const auto& process : chain) {
    const std::string type = process.value("type", std::string());
    if (type == "openvins" || type == "white") white += DensityOf<WhiteDensityKeys>(process);
    if (type == "openvins" || type == "random_walk") walk += DensityOf<RandomWalkKeys>(process);
  }
  return {{"noise_density", white}, {"random_walk", walk}};
}

std::string ImuSensorYaml(const ImuParams& imu) {
  const nlohmann::json params = WriteParams(imu);
  const nlohmann::json gyro = ChainDensities(params["gyro_noise"]);
  const nlohmann::json accel = ChainDensities(params["accel_noise"]);
  return absl::StrCat(
      "%YAML:1.0\n# Written by visim. Noise densities in continuous-time units.\n"
      "sensor_type: imu\n"
      "comment: visim simulated IMU\n"
      "T_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, "
      "1.0, "
      "0.0, 0.0, 0.0, 0.0, 1.0]\n",
      "rate_hz: ", Number(imu.rate_hz), "\n",
      "gyroscope_noise_density: ", Number(gyro["noise_density"].get<double>()), "\n",
      "gyroscope_random_walk: ", Number(gyro["random_walk"].get<double>()), "\n",
      "accelerometer_noise_density: ", Number(accel["noise_density"].get<double>()), "\n",
      "accelerometer_random_walk: ", Number(accel["random_walk"].get<double>()), "\n");
}

std::string KalibrImuYaml(const nlohmann::json& imu) {
  const nlohmann::json gyro = ChainDensities(imu["gyro_noise"]);
  const nlohmann::json accel = ChainDensities(imu["accel_noise"]);
  const nlohmann::json& intr = imu["intrinsics"];
  return absl::StrCat(
      "%YAML:1.0\n# Written by visim (Kalibr / OpenVINS imu chain layout).\n\nimu0:\n"
      "  T_i_b:\n",
      MatrixRows(nlohmann::json::array({{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}),
                 "    "),
      "  accelerometer_noise_density: ", Number(accel["noise_density"].get<double>()), "\n",
      "  accelerometer_random_walk: ", Number(accel["random_walk"].get<double>()), "\n",
      "  gyroscope_noise_density: ", Number(gyro["noise_density"].get<double>()), "\n",
      "  gyroscope_random_walk: ", Number(gyro["random_walk"].get<double>()), "\n",
      "  rostopic: /imu0\n  time_offset: 0.0\n",
      "  update_rate: ", Number(imu["rate_hz"].get<double>()), "\n", "  model: \"",
      intr["model"].get<std::string>(), "\"\n", "  Tw:\n", MatrixRows(intr["Tw"], "    "),
      "  R_IMUtoGYRO:\n", MatrixRows(intr["R_IMUtoGYRO"], "    "), "  Ta:\n",
      MatrixRows(intr["Ta"], "    "), "  R_IMUtoACC:\n", MatrixRows(intr["R_IMUtoACC"], "    "),
      "  Tg:\n", MatrixRows(intr["Tg"], "    "));
}

std::string CameraSensorYaml(const nlohmann::json& camera) {
  const nlohmann::json& model = camera["model"];
  std::string t_bs;
  for (const auto& row : camera["T_IC"]) {
    for (const auto& v : row)
      absl::StrAppend(&t_bs, t_bs.empty() ? "" : ", ", Number(v.get<double>()));
  }
  std::string distortion;
  for (const auto& v : model.value("distortion", nlohmann::json::array())) {
    absl::StrAppend(&distortion, distortion.empty() ? "" : ", ", Number(v.get<double>()));
  }
  return absl::StrCat(
      "%YAML:1.0\n# Written by visim. T_BS is the camera in the IMU (body) frame.\n"
      "sensor_type: camera\ncomment: ",
      camera.value("name", std::string("camera")), "\n", "T_BS:\n  cols: 4\n  rows: 4\n  data: [",
      t_bs, "]\n", "rate_hz: ", Number(camera.value("rate_hz", 0.0)), "\n", "resolution: [",
      model.value("width", 0), ", ", model.value("height", 0), "]\n",
      "camera_model: ", model.value("type", std::string()), "\n", "intrinsics: [",
      Number(model.value("fx", 0.0)), ", ", Number(model.value("fy", 0.0)), ", ",
      Number(model.value("cx", 0.0)), ", ", Number(model.value("cy", 0.0)), "]\n",
      "distortion_coefficients: [", distortion, "]\n",
      "time_offset_s: ", Number(camera.value("time_offset_s", 0.0)), "\n");
}

std::string KalibrCamchainYaml(const nlohmann::json& cameras) {
  std::string out = "%YAML:1.0\n# Written by visim (Kalibr camchain-imucam layout).\n\n";
  for (size_t i = 0; i < cameras.size(); ++i) {
    const nlohmann::json& camera = cameras[i];
    const nlohmann::json& model = camera["model"];
    const std::string type = model.value("type", std::string());
    // Kalibr names: camera_model + distortion_model; ds/eucm put their two parameters first.
    std::string camera_model = "pinhole", distortion_model = "none";
    std::vector<double> intrinsics, distortion;
    for (const char* key : {"fx", "fy", "cx", "cy"}) intrinsics.push_back(model.value(key, 0.0));
    const std::vector<double> coefficients = model.value("distortion", std::vector<double>());
    if (type == "pinhole_radtan") {
      distortion_model = "radtan";
      distortion = coefficients;
    } else if (type == "equidistant") {
      distortion_model = "equidistant";
      distortion = coefficients;
    } else if (type == "double_sphere" || type == "eucm") {
      camera_model = type == "double_sphere" ? "ds" : "eucm";
      intrinsics.insert(intrinsics.begin(), coefficients.begin(), coefficients.end());
    }
    const auto list = [](const std::vector<double>& values) {
      std::string s = "[";
      for (size_t k = 0; k < values.size(); ++k)
        absl::StrAppend(&s, k ? ", " : "", Number(values[k]));
      return s + "]";
    };
    absl::StrAppend(&out, "cam", i, ":\n  T_imu_cam:\n", MatrixRows(camera["T_IC"], "    "),
                    "  camera_model: ", camera_model, "\n  distortion_model: ", distortion_model,
                    "\n  intrinsics: ", list(intrinsics),
                    "\n  distortion_coeffs: ", list(distortion), "\n  resolution: [",
                    model.value("width", 0), ", ", model.value("height", 0),
                    "]\n  timeshift_cam_imu: ", Number(camera.value("time_offset_s", 0.0)),
                    "\n  rostopic: /cam", i, "/image_raw\n");
  }
  return out;
}

}  // namespace visim
