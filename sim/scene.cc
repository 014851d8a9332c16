#include "sim/scene.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/echo.h"
#include "base/status_macros.h"

namespace visim {

nlohmann::json SceneParams::DefaultOutputs(bool with_images) {
  nlohmann::json outputs = nlohmann::json::array(
      {{{"type", "euroc"}}, {{"type", "tum_groundtruth"}}, {{"type", "calibration"}}});
  if (with_images) outputs.push_back({{"type", "euroc_images"}});
  return outputs;
}

void SceneParams::Validate(const std::string& path, ConfigErrors* errors) const {
  if (feature_map.has_value() && !cameras.has_value()) {
    errors->Add(JoinPath(path, "feature_map"), "a feature map needs \"cameras\"");
  }
  if (render.has_value() && !cameras.has_value()) {
    errors->Add(JoinPath(path, "render"), "rendering images needs \"cameras\"");
  }
  if (render.has_value() && !world.has_value()) {
    errors->Add(JoinPath(path, "render"), "rendering images needs a \"world\"");
  }
  // The cameras a renderer is told to render, by name: each one of the rig's, once.
  const nlohmann::json* rendered =
      render.has_value() && cameras.has_value() && render->config.contains("cameras")
          ? &render->config["cameras"]
          : nullptr;
  if (rendered != nullptr && rendered->is_array()) {
    std::vector<std::string> names;
    for (size_t i = 0; i < cameras->cameras.size(); ++i) {
      names.push_back(cameras->cameras[i].NameAt(i));
    }
    std::set<std::string> listed;
    for (size_t k = 0; k < rendered->size(); ++k) {
      if (!(*rendered)[k].is_string()) continue;  // the renderer's own reader says so
      const std::string name = (*rendered)[k].get<std::string>();
      const std::string at = IndexPath(JoinPath(JoinPath(path, "render"), "cameras"), k);
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        errors->Add(at, absl::StrCat("no camera \"", EchoValue(name),
                                     "\" (cameras: ", absl::StrJoin(names, ", "), ")"));
      } else if (!listed.insert(name).second) {
        errors->Add(at, absl::StrCat("camera \"", name, "\" is listed twice"));
      }
    }
  }
  // Two outputs of one type write the same files over each other (and one summary entry).
  for (size_t i = 0; i < outputs.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (outputs[i].type() != outputs[j].type()) continue;
      errors->Add(
          IndexPath(JoinPath(path, "outputs"), i),
          absl::StrCat("a second \"", outputs[i].type(), "\" output (", IndexPath("outputs", j),
                       " is one): a scene has one output of each type (two would write "
                       "over each other's files and summary entry)"));
      break;
    }
  }
}

absl::StatusOr<SceneParams> ReadScene(const nlohmann::json& scene, const std::string& source,
                                      const std::string& base_dir, const PathLocator& locate) {
  nlohmann::json resolved = scene;
  // Filled in here rather than as a struct default so the resolved config shows every output's
  // own defaults, and `"outputs": []` still means none.
  if (resolved.is_object() && !resolved.contains("outputs")) {
    resolved["outputs"] = SceneParams::DefaultOutputs(resolved.contains("render"));
  }
  if (resolved.is_object() && resolved.contains("cameras") && !resolved.contains("feature_map")) {
    resolved["feature_map"] = {{"type", "random_rays"}};
  }
  SceneParams params;
  ConfigErrors errors;
  errors.set_input_folder(base_dir);
  ReadParamsInto(resolved, "", &params, &errors);
  if (!errors.empty()) return errors.ToStatus(source, locate);
  params.inputs = errors.inputs();
  // Each camera by the name the run gives it (its files, noise stream and render list use it),
  // so the resolved config says "cam0" rather than "".
  if (params.cameras.has_value()) {
    std::vector<CameraParams>& cameras = params.cameras->cameras;
    for (size_t i = 0; i < cameras.size(); ++i) cameras[i].name = cameras[i].NameAt(i);
  }
  return params;
}

absl::StatusOr<nlohmann::json> ResolveSceneInputs(const nlohmann::json& scene,
                                                  const std::string& source,
                                                  const std::string& base_dir,
                                                  const PathLocator& locate) {
  VISIM_ASSIGN_OR_RETURN(const SceneParams params, ReadScene(scene, source, base_dir, locate));
  return WriteParams(params);
}

}  // namespace visim
