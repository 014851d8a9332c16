#include "sim/scene.h"

namespace visim {
namespace {

bool IsFileKey(const std::string& key) {
  return key == "file" || (key.size() > 5 && key.compare(key.size() - 5, 5, "_file") == 0);
}

}  // namespace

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
}

nlohmann::json ResolveRelativeFiles(const nlohmann::json& scene, const std::string& base_dir) {
  if (base_dir.empty()) return scene;
  if (scene.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : scene) out.push_back(ResolveRelativeFiles(e, base_dir));
    return out;
  }
  if (!scene.is_object()) return scene;
  nlohmann::json out = nlohmann::json::object();
  for (auto it = scene.begin(); it != scene.end(); ++it) {
    if (IsFileKey(it.key()) && it->is_string()) {
      const std::string value = it->get<std::string>();
      out[it.key()] = (value.empty() || value[0] == '/') ? value : base_dir + "/" + value;
    } else {
      out[it.key()] = ResolveRelativeFiles(*it, base_dir);
    }
  }
  return out;
}

absl::StatusOr<SceneParams> ReadScene(const nlohmann::json& scene, const std::string& source,
                                      const std::string& base_dir) {
  nlohmann::json resolved = ResolveRelativeFiles(scene, base_dir);
  // Filled in here rather than as a struct default so the resolved config shows every output's
  // own defaults, and `"outputs": []` still means none.
  if (resolved.is_object() && !resolved.contains("outputs")) {
    resolved["outputs"] = SceneParams::DefaultOutputs(resolved.contains("render"));
  }
  if (resolved.is_object() && resolved.contains("cameras") && !resolved.contains("feature_map")) {
    resolved["feature_map"] = {{"type", "random_rays"}};
  }
  return ReadParams<SceneParams>(resolved, "", source);
}

}  // namespace visim
