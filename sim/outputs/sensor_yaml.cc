#include "sim/outputs/sensor_yaml.h"

#include <memory>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "camera/camera_model.h"
#include "io/text_writer.h"
#include "noise/chain_densities.h"
#include "plugins/registry.h"

namespace visim {
namespace {

// Shortest round-trip text that YAML 1.1 readers also take as a number: their float needs a
// point, so PyYAML (which Kalibr reads with) would load "1e-04" as a string; "1.0e-04" is the
// same double to every reader. (The exponent's sign, which YAML 1.1 also needs, is always
// written.)
std::string Number(double v) {
  std::string s;
  AppendDouble(&s, v);
  const size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

std::string List(const std::vector<double>& values) {
  std::string s = "[";
  for (size_t k = 0; k < values.size(); ++k) absl::StrAppend(&s, k ? ", " : "", Number(values[k]));
  return s + "]";
}

std::string MatrixRows(const Eigen::MatrixXd& m, const char* indent) {
  std::string out;
  for (int r = 0; r < m.rows(); ++r) {
    absl::StrAppend(&out, indent, "- [");
    for (int c = 0; c < m.cols(); ++c) absl::StrAppend(&out, c ? ", " : "", Number(m(r, c)));
    absl::StrAppend(&out, "]\n");
  }
  return out;
}

Eigen::MatrixXd FromRows(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = rows[r][c].get<double>();
  return m;
}

// EuRoC's `cols/rows/data` form of a 4x4 matrix, row-major.
std::string EurocMatrix(const Eigen::Matrix4d& m) {
  std::vector<double> data;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) data.push_back(m(r, c));
  return absl::StrCat("  cols: 4\n  rows: 4\n  data: ", List(data), "\n");
}

Eigen::Matrix4d Inverse(const Eigen::Matrix4d& T) {
  Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
  inv.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>().transpose();
  inv.topRightCorner<3, 1>() = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  return inv;
}

// One camera of a calibration: its lens, built through the registry from the calibration's own
// config, the names the lens declares and its extrinsics.
struct CalibratedCamera {
  std::unique_ptr<CameraModel> lens;
  LensNames names;
  Eigen::Matrix4d T_IC;
  const nlohmann::json* json = nullptr;
  std::string path;  // "cameras[i].model (camera "name")", for errors
};

absl::StatusOr<CalibratedCamera> LoadCamera(const nlohmann::json& camera, size_t index) {
  const std::string path = absl::StrCat("cameras[", index, "].model");
  CalibratedCamera out;
  out.path = absl::StrCat(path, " (camera \"", camera.value("name", std::string("?")), "\")");
  VISIM_ASSIGN_OR_RETURN(out.lens, Registry<CameraModel>::Get().Create(camera["model"], path));
  out.names = out.lens->names();
  out.T_IC = FromRows(camera["T_IC"]);
  out.json = &camera;
  if (out.names.kalibr_camera_model.empty() || out.names.kalibr_distortion_model.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": lens \"", out.lens->type(),
                     "\" declares no Kalibr camera_model/distortion_model (CameraModel::names()), "
                     "so no calibration file can name it"));
  }
  return out;
}

absl::StatusOr<std::vector<CalibratedCamera>> LoadCameras(const nlohmann::json& cameras) {
  std::vector<CalibratedCamera> out;
  for (size_t i = 0; i < cameras.size(); ++i) {
    VISIM_ASSIGN_OR_RETURN(CalibratedCamera camera, LoadCamera(cameras[i], i));
    out.push_back(std::move(camera));
  }
  return out;
}

// The lens's distortion coefficients in a four-coefficient format (radial-tangential or
// equidistant): a lens without distortion (the pinhole) writes four zeros. `format` names the file
// for the error (the calibration output adds the switch that skips its files).
absl::StatusOr<std::vector<double>> FourCoefficients(const CalibratedCamera& camera,
                                                     const char* format) {
  const std::vector<double> k = camera.lens->intrinsics();
  std::vector<double> d(k.begin() + 4, k.end());
  if (d.empty()) d.assign(4, 0.0);
  if (d.size() != 4) {
    return absl::FailedPreconditionError(absl::StrCat(
        camera.path, ": lens \"", camera.lens->type(), "\" has ", d.size(),
        " distortion coefficients, and ", format,
        " takes four: give the lens four, or leave out what writes that file (the rosbag output's "
        "CameraInfo takes five)"));
  }
  return d;
}

// Kalibr's split of the parameters: `intrinsics` holds the leading projection parameters
// (ds: xi alpha; eucm: alpha beta), then fu fv pu pv; `distortion_coeffs` the rest.
void KalibrIntrinsics(const CalibratedCamera& camera, std::vector<double>* intrinsics,
                      std::vector<double>* distortion) {
  const std::vector<double> k = camera.lens->intrinsics();
  const auto lead = k.begin() + 4 + camera.names.kalibr_leading_intrinsics;
  intrinsics->assign(k.begin() + 4, lead);
  intrinsics->insert(intrinsics->end(), k.begin(), k.begin() + 4);
  distortion->assign(lead, k.end());
}

// Whether the fields of view of two cameras share a point: some pixel of a 16 x 16 grid over
// `a`'s image, at 0.5, 2, 8 or 32 m along its ray, lands in `b`'s image (or the same from b to a).
// This is what Kalibr's cam_overlaps lists.
bool SeesInto(const CalibratedCamera& a, const CalibratedCamera& b) {
  const Eigen::Matrix4d T_CbCa = Inverse(b.T_IC) * a.T_IC;
  constexpr int kGrid = 16;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const Eigen::Vector2d uv((i + 0.5) * a.lens->width() / kGrid,
                               (j + 0.5) * a.lens->height() / kGrid);
      Eigen::Vector3d bearing;
      if (!a.lens->Unproject(uv, &bearing)) continue;
      for (double distance : {0.5, 2.0, 8.0, 32.0}) {
        const Eigen::Vector3d p_Cb =
            T_CbCa.topLeftCorner<3, 3>() * (distance * bearing) + T_CbCa.topRightCorner<3, 1>();
        Eigen::Vector2d pixel;
        if (b.lens->Project(p_Cb, &pixel) && b.lens->InImage(pixel)) return true;
      }
    }
  }
  return false;
}

std::string Overlaps(const std::vector<CalibratedCamera>& cameras, size_t i) {
  std::string out = "[";
  bool first = true;
  for (size_t j = 0; j < cameras.size(); ++j) {
    if (j == i || !(SeesInto(cameras[i], cameras[j]) || SeesInto(cameras[j], cameras[i]))) continue;
    absl::StrAppend(&out, first ? "" : ", ", j);
    first = false;
  }
  return out + "]";
}

std::string Resolution(const CalibratedCamera& camera) {
  return absl::StrCat("[", camera.lens->width(), ", ", camera.lens->height(), "]");
}

double TimeOffset(const CalibratedCamera& camera) {
  return camera.json->value("time_offset_s", 0.0);
}

}  // namespace

std::string ImuSensorYaml(const ImuParams& imu) {
  const nlohmann::json params = WriteParams(imu);
  const NoiseDensities gyro = ChainDensities(params["gyro_noise"]);
  const NoiseDensities accel = ChainDensities(params["accel_noise"]);
  return absl::StrCat(kYamlHeader,
                      "# Written by visim. Noise densities in continuous-time units.\n",
                      "sensor_type: imu\ncomment: visim simulated IMU\nT_BS:\n",
                      EurocMatrix(Eigen::Matrix4d::Identity()), "rate_hz: ", Number(imu.rate_hz),
                      "\n", "gyroscope_noise_density: ", Number(gyro.noise_density), "\n",
                      "gyroscope_random_walk: ", Number(gyro.random_walk), "\n",
                      "accelerometer_noise_density: ", Number(accel.noise_density), "\n",
                      "accelerometer_random_walk: ", Number(accel.random_walk), "\n");
}

absl::StatusOr<std::string> CameraSensorYaml(const nlohmann::json& camera, size_t index) {
  VISIM_ASSIGN_OR_RETURN(const CalibratedCamera cam, LoadCamera(camera, index));
  std::vector<double> intrinsics, distortion;
  KalibrIntrinsics(cam, &intrinsics, &distortion);
  const std::string& model = cam.names.euroc_distortion_model;
  if (model == "radial-tangential" || model == "equidistant") {
    VISIM_ASSIGN_OR_RETURN(distortion,
                           FourCoefficients(cam, "EuRoC's sensor.yaml (the euroc output)"));
  }
  return absl::StrCat(
      kYamlHeader,
      "# Written by visim. T_BS is the camera in the IMU (body) frame.\n"
      "sensor_type: camera\ncomment: ",
      camera.value("name", std::string("camera")), "\nT_BS:\n", EurocMatrix(cam.T_IC),
      "rate_hz: ", Number(camera.value("rate_hz", 0.0)), "\nresolution: ", Resolution(cam),
      "\ncamera_model: ", cam.names.kalibr_camera_model, "\nintrinsics: ", List(intrinsics),
      "\ndistortion_model: ", model, "\ndistortion_coefficients: ", List(distortion),
      "\ntime_offset_s: ", Number(TimeOffset(cam)), "\n");
}

std::string KalibrImuYaml(const nlohmann::json& imu) {
  const NoiseDensities gyro = ChainDensities(imu["gyro_noise"]);
  const NoiseDensities accel = ChainDensities(imu["accel_noise"]);
  return absl::StrCat(
      kYamlHeader, "# Written by visim (Kalibr imu.yaml). Noise densities in continuous time.\n",
      "accelerometer_noise_density: ", Number(accel.noise_density), "\n",
      "accelerometer_random_walk: ", Number(accel.random_walk), "\n",
      "gyroscope_noise_density: ", Number(gyro.noise_density), "\n",
      "gyroscope_random_walk: ", Number(gyro.random_walk), "\n", "rostopic: /imu0\n",
      "update_rate: ", Number(imu["rate_hz"].get<double>()), "\n");
}

std::string OpenVinsImuChainYaml(const nlohmann::json& imu) {
  const NoiseDensities gyro = ChainDensities(imu["gyro_noise"]);
  const NoiseDensities accel = ChainDensities(imu["accel_noise"]);
  const nlohmann::json& intr = imu["intrinsics"];
  return absl::StrCat(
      kYamlHeader, "# Written by visim (OpenVINS kalibr_imu_chain.yaml).\nimu0:\n  T_i_b:\n",
      MatrixRows(Eigen::Matrix4d::Identity(), "    "),
      "  accelerometer_noise_density: ", Number(accel.noise_density), "\n",
      "  accelerometer_random_walk: ", Number(accel.random_walk), "\n",
      "  gyroscope_noise_density: ", Number(gyro.noise_density), "\n",
      "  gyroscope_random_walk: ", Number(gyro.random_walk), "\n",
      "  rostopic: /imu0\n  time_offset: 0.0\n",
      "  update_rate: ", Number(imu["rate_hz"].get<double>()), "\n", "  model: \"",
      intr["model"].get<std::string>(), "\"\n", "  Tw:\n", MatrixRows(FromRows(intr["Tw"]), "    "),
      "  R_IMUtoGYRO:\n", MatrixRows(FromRows(intr["R_IMUtoGYRO"]), "    "), "  Ta:\n",
      MatrixRows(FromRows(intr["Ta"]), "    "), "  R_IMUtoACC:\n",
      MatrixRows(FromRows(intr["R_IMUtoACC"]), "    "), "  Tg:\n",
      MatrixRows(FromRows(intr["Tg"]), "    "));
}

absl::StatusOr<std::string> KalibrCamchainYaml(const nlohmann::json& cameras) {
  VISIM_ASSIGN_OR_RETURN(const std::vector<CalibratedCamera> cams, LoadCameras(cameras));
  std::string out = absl::StrCat(
      kYamlHeader,
      "# Written by visim (Kalibr camchain-imucam.yaml). T_cam_imu takes IMU coordinates to\n"
      "# camera coordinates; T_cn_cnm1 takes the previous camera's coordinates to this one's.\n");
  for (size_t i = 0; i < cams.size(); ++i) {
    const CalibratedCamera& cam = cams[i];
    std::vector<double> intrinsics, distortion;
    KalibrIntrinsics(cam, &intrinsics, &distortion);
    // Kalibr's radtan and equidistant distortions have four coefficients.
    const std::string& kalibr_model = cam.names.kalibr_distortion_model;
    if (kalibr_model == "radtan" || kalibr_model == "equidistant") {
      VISIM_ASSIGN_OR_RETURN(distortion, FourCoefficients(cam, "Kalibr's camchain-imucam.yaml"));
    }
    absl::StrAppend(&out, "cam", i, ":\n  T_cam_imu:\n", MatrixRows(Inverse(cam.T_IC), "    "));
    if (i > 0) {
      absl::StrAppend(&out, "  T_cn_cnm1:\n",
                      MatrixRows(Inverse(cam.T_IC) * cams[i - 1].T_IC, "    "));
    }
    absl::StrAppend(&out, "  cam_overlaps: ", Overlaps(cams, i),
                    "\n  camera_model: ", cam.names.kalibr_camera_model,
                    "\n  distortion_coeffs: ", List(distortion),
                    "\n  distortion_model: ", cam.names.kalibr_distortion_model,
                    "\n  intrinsics: ", List(intrinsics), "\n  resolution: ", Resolution(cam),
                    "\n  rostopic: /cam", i,
                    "/image_raw\n  timeshift_cam_imu: ", Number(TimeOffset(cam)), "\n");
  }
  return out;
}

absl::StatusOr<std::string> OpenVinsImucamChainYaml(const nlohmann::json& cameras) {
  VISIM_ASSIGN_OR_RETURN(const std::vector<CalibratedCamera> cams, LoadCameras(cameras));
  std::string out = absl::StrCat(
      kYamlHeader,
      "# Written by visim (OpenVINS kalibr_imucam_chain.yaml). T_imu_cam is the camera in the\n"
      "# IMU frame (R_CtoI, p_CinI).\n");
  for (size_t i = 0; i < cams.size(); ++i) {
    const CalibratedCamera& cam = cams[i];
    if (cam.names.openvins_distortion_model.empty()) {
      return absl::FailedPreconditionError(
          absl::StrCat(cam.path, ": OpenVINS has no model for lens \"", cam.lens->type(), "\""));
    }
    VISIM_ASSIGN_OR_RETURN(const std::vector<double> distortion,
                           FourCoefficients(cam, "OpenVINS's kalibr_imucam_chain.yaml"));
    const std::vector<double> k = cam.lens->intrinsics();
    absl::StrAppend(&out, "cam", i, ":\n  T_imu_cam:\n", MatrixRows(cam.T_IC, "    "),
                    "  cam_overlaps: ", Overlaps(cams, i), "\n  camera_model: pinhole",
                    "\n  distortion_coeffs: ", List(distortion),
                    "\n  distortion_model: ", cam.names.openvins_distortion_model,
                    "\n  intrinsics: ", List({k[0], k[1], k[2], k[3]}),
                    "\n  resolution: ", Resolution(cam), "\n  rostopic: /cam", i,
                    "/image_raw\n  timeshift_cam_imu: ", Number(TimeOffset(cam)), "\n");
  }
  return out;
}

}  // namespace visim
