#ifndef VISIM_SIM_SCENE_H_
#define VISIM_SIM_SCENE_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "features/feature_map_generator.h"
#include "imu/imu.h"
#include "nlohmann/json.hpp"
#include "noise/seed_set.h"
#include "plugins/registry.h"
#include "render/image_renderer.h"
#include "rig/camera_rig.h"
#include "sim/dynamics_guard.h"
#include "sim/output_sink.h"
#include "sim/perturbation.h"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"
#include "world/world.h"

namespace visim {

// The whole scene a simulation runs, read strictly from JSON (see README, "Writing a scene").
// A missing `imu` or `cameras` section means the scene has no such sensor, and nothing of it
// is built.
struct SceneParams {
  std::string name = "scene";
  PluginSpec<Trajectory> trajectory;
  std::optional<ImuParams> imu;
  std::optional<CameraRigParams> cameras;
  double camera_rate_hz = 10.0;
  std::optional<PluginSpec<FeatureMapGenerator>> feature_map;
  std::optional<PluginSpec<World>> world;
  std::optional<PluginSpec<ImageRenderer>> render;
  SeedSet seeds;
  double start_distance_m = 1.1;
  std::optional<double> start_rule_step_s;
  std::optional<double> duration_s;
  PerturbationParams perturbation;
  DynamicsGuardParams dynamics;
  std::vector<PluginSpec<OutputSink>> outputs;  // ReadScene fills DefaultOutputs() if absent
  // Not a field: the files the scene reads (every Field().InputPath() of it and of its plugins,
  // resolved, at its JSON path), filled by ReadScene, so that a run refuses an output folder that
  // holds one (RunScene).
  std::vector<InputFileRef> inputs;

  template <typename V>
  void Fields(V& v) {
    v("name", name, Field().Doc("free text used in summaries"));
    v("trajectory", trajectory, Field().Required());
    v("imu", imu, Field().Doc("the IMU; absent: no IMU"));
    v("cameras", cameras, Field().Doc("the camera rig; absent: no cameras, no map"));
    v("camera_rate_hz", camera_rate_hz,
      Field()
          .Positive()
          .Max(kMaxCameraRateHz)
          .Doc("frame rate of cameras that do not set their own"));
    v("feature_map", feature_map,
      Field().Doc("map generator (default random_rays); only built with cameras"));
    v("world", world,
      Field().Doc("textured scene geometry (world category); absent: no world is built"));
    v("render", render,
      Field().Doc("camera images of the world (renderer category); absent: no images, no "
                  "renderer is built"));
    v("seeds", seeds);
    v("start_distance_m", start_distance_m,
      Field().NonNegative().Doc("start once the path has moved this far (OpenVINS "
                                "sim_distance_threshold); 0 starts at once"));
    v("start_rule_step_s", start_rule_step_s,
      Field()
          .Positive()
          .Max(kMaxSeconds)
          .Doc("step of the start rule; default the first camera's period, or 0.1"));
    v("duration_s", duration_s,
      Field().Positive().Max(kMaxSeconds).Doc("simulate at most this long after the start"));
    v("perturbation", perturbation);
    v("dynamics", dynamics,
      Field().Doc("limits the simulated motion is checked against, and what to do over them"));
    v("outputs", outputs, Field().Doc("dataset writers"));
  }

  // EuRoC folder, TUM ground truth and calibration files (and the EuRoC images when
  // `with_images`).
  static nlohmann::json DefaultOutputs(bool with_images = false);
  void Validate(const std::string& path, ConfigErrors* errors) const;
};

// Reads a scene, reporting every problem at once (InvalidArgument naming `source` and the JSON
// paths). Every input path a plugin declares (Field().InputPath()) that is relative is taken
// relative to `base_dir`, the folder of the scene file, and held as an absolute path, so the
// resolved config (WriteParams) reruns from any folder; empty `base_dir` keeps paths as given.
// Output names are not paths of this kind and stay as given. `locate`, if given, tells each
// error where its value was given (JsonLines for a scene file).
absl::StatusOr<SceneParams> ReadScene(const nlohmann::json& scene, const std::string& source,
                                      const std::string& base_dir,
                                      const PathLocator& locate = nullptr);

// The scene as its resolved config: ReadScene, then every field written back (defaults filled
// in, input paths absolute).
absl::StatusOr<nlohmann::json> ResolveSceneInputs(const nlohmann::json& scene,
                                                  const std::string& source,
                                                  const std::string& base_dir,
                                                  const PathLocator& locate = nullptr);

}  // namespace visim

#endif  // VISIM_SIM_SCENE_H_
