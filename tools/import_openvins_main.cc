// `import_openvins`: turns an OpenVINS estimator config (with the Kalibr chain files it names)
// into a visim scene, validated before it is written.
//   bazel run //tools:import_openvins -- estimator_config.yaml --trajectory=poses.txt
//   --out=scene.json

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "base/input_file.h"
#include "importers/openvins_config.h"
#include "importers/openvins_scene.h"
#include "io/atomic_file.h"
#include "sim/scene.h"
#include "tools/cli.h"

ABSL_FLAG(std::string, out, "", "scene JSON to write; empty prints it");
ABSL_FLAG(std::string, trajectory, "",
          "pose file for the scene (default: the config's sim_traj_path as written)");
ABSL_FLAG(std::string, name, "imported_openvins", "scene name");

namespace {

constexpr char kTool[] = "import_openvins";
constexpr char kUsage[] =
    "import_openvins estimator_config.yaml [--trajectory=FILE] [--out=scene.json] [--name=NAME]\n"
    "Exit codes: 0 ok, 2 bad usage or unreadable config, 1 runtime failure.";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(argc, argv, kUsage, &positional)) return visim::cli::kExitBadInput;
  if (positional.size() != 1) {
    std::fprintf(stderr, "%s: expected one estimator config file\n\n%s\n", kTool, kUsage);
    return visim::cli::kExitBadInput;
  }
  auto config = visim::ReadOpenVinsConfig(visim::cli::ResolveUserPath(positional[0]));
  if (!config.ok()) return visim::cli::Fail(kTool, config.status());

  std::string trajectory = absl::GetFlag(FLAGS_trajectory);
  if (!trajectory.empty()) {
    // Absolute: the scene reads a relative file from its own folder, not from here.
    trajectory = std::filesystem::absolute(visim::cli::ResolveUserPath(trajectory))
                     .lexically_normal()
                     .string();
    if (const absl::Status readable = visim::CheckInputFile(trajectory); !readable.ok()) {
      return visim::cli::Fail(
          kTool, absl::Status(readable.code(), absl::StrCat("--trajectory: ", readable.message())));
    }
  }
  const nlohmann::json scene =
      visim::SceneFromOpenVins(*config, absl::GetFlag(FLAGS_name), trajectory);
  // Validate what we produce, so an import never writes a scene that simulate would reject.
  // A file given with --trajectory was not the config's sim_traj_path.
  if (!trajectory.empty()) config->lines.erase("sim_traj_path");
  auto checked = visim::ReadScene(scene, "imported scene", "", visim::ImportedLocator(*config));
  if (!checked.ok()) return visim::cli::Fail(kTool, checked.status());

  // OpenVINS takes cam0's time offset for every camera: a camera with its own is told.
  for (size_t i = 1; i < config->cameras.size(); ++i) {
    const double own = config->cameras[i].timeshift_cam_imu;
    const double first = config->cameras.front().timeshift_cam_imu;
    if (own == first) continue;
    std::fprintf(stderr,
                 "%s: warning: cam%zu's timeshift_cam_imu (%s s) is not cam0's (%s s): OpenVINS "
                 "uses cam0's for every camera, and so does the scene (cameras.cameras[%zu]."
                 "time_offset_s gives cam%zu its own)\n",
                 kTool, i, absl::StrCat(own).c_str(), absl::StrCat(first).c_str(), i, i);
  }

  // Without --trajectory the scene keeps the config's sim_traj_path, which OpenVINS resolves in
  // its ROS workspace: say so when that file is not where the scene will look for it.
  if (trajectory.empty()) {
    const std::string kept = scene["trajectory"].value("file", std::string());
    // A relative file is read from the scene file's folder (or, printed, from here).
    const std::string scene_path = visim::cli::ResolveUserPath(
        absl::GetFlag(FLAGS_out).empty() ? "scene.json" : absl::GetFlag(FLAGS_out));
    const std::string where =
        kept.empty() || kept[0] == '/'
            ? kept
            : (std::filesystem::path(scene_path).parent_path() / kept).string();
    if (access(where.c_str(), R_OK) != 0) {
      std::fprintf(stderr,
                   "%s: warning: the scene's trajectory.file is the config's sim_traj_path \"%s\", "
                   "which is not a readable file from here (OpenVINS resolves it in its ROS "
                   "workspace): pass --trajectory=FILE, or edit the scene\n",
                   kTool, kept.c_str());
    }
  }
  const std::string text = scene.dump(2) + "\n";
  const std::string out = absl::GetFlag(FLAGS_out);
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
    return visim::cli::kExitOk;
  }
  const absl::Status written = visim::WriteFileAtomically(visim::cli::ResolveUserPath(out), text);
  if (!written.ok()) return visim::cli::Fail(kTool, written);
  return visim::cli::kExitOk;
}
