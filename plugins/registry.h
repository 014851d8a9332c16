#ifndef VISIM_PLUGINS_REGISTRY_H_
#define VISIM_PLUGINS_REGISTRY_H_

// One registry per plugin category, keyed by the `type` string of a JSON object.
//
// An interface names its category:
//   class CameraModel {
//    public:
//     static constexpr char kCategory[] = "camera_model";
//     static constexpr char kCategoryDescription[] = "lens models that project 3D points";
//     ...
//   };
// A plugin has a params struct (see params.h) and a factory, and registers in its .cc:
//   class PinholeCamera : public CameraModel {
//    public:
//     using Params = PinholeParams;
//     static absl::StatusOr<std::unique_ptr<PinholeCamera>> Create(const Params& params);
//   };
//   VISIM_REGISTER_PLUGIN(CameraModel, PinholeCamera, "pinhole", "pinhole without distortion");
// and its cc_library has `alwayslink = 1`, so linking it is what registers it.

#include <algorithm>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/echo.h"
#include "base/status_macros.h"
#include "nlohmann/json.hpp"
#include "plugins/catalog.h"
#include "plugins/config_errors.h"
#include "plugins/params.h"
#include "plugins/plugin_library.h"

namespace visim {

template <typename Interface>
class Registry {
 public:
  // Builds an instance from a config that `resolve` has already accepted.
  using Factory = std::function<absl::StatusOr<std::unique_ptr<Interface>>(
      const nlohmann::json& config, const std::string& path)>;
  // Checks a config (its "type" included) strictly and returns it with every default filled in;
  // problems go to `errors` with their JSON paths.
  using Resolver = std::function<nlohmann::json(const nlohmann::json& config,
                                                const std::string& path, ConfigErrors* errors)>;

  struct Entry {
    std::string name;
    std::string description;
    Resolver resolve;
    Factory create;
    nlohmann::json default_config;  // includes "type"
    std::vector<std::pair<std::string, std::string>>
        field_docs;       // (key, text) per documented field
    std::string library;  // the plugin library that registered it; "" if linked in (Register)
  };

  // The category's registry: a function-local static that is never destroyed.
  static Registry& Get() {
    static Registry* registry = [] {
      auto* r = new Registry();
      AnnounceCategory(CategoryInfo{Interface::kCategory, Interface::kCategoryDescription,
                                    [r] { return r->Describe(); }});
      return r;
    }();
    return *registry;
  }

  // AlreadyExists if the name is taken; the message names the plugin library loading, if one
  // is (plugin_library.h), and the one that has the name.
  absl::Status Register(Entry entry) {
    if (entry.name.empty()) return absl::InvalidArgumentError("plugin name is empty");
    entry.library = PluginLibraryBeingLoaded();
    if (auto taken = entries_.find(entry.name); taken != entries_.end()) {
      const std::string plugin =
          absl::StrCat(Interface::kCategory, " \"", EchoValue(entry.name), "\"");
      if (entry.library.empty()) {
        return absl::AlreadyExistsError(absl::StrCat(plugin, " is registered twice"));
      }
      return absl::AlreadyExistsError(absl::StrCat(
          entry.library, " registers ", plugin, ", which ",
          taken->second.library.empty() ? std::string("visim already has")
                                        : absl::StrCat(taken->second.library, " registered first"),
          " (rename the plugin)"));
    }
    std::string name = entry.name;
    entries_.emplace(std::move(name), std::move(entry));
    return absl::OkStatus();
  }

  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& [name, entry] : entries_) names.push_back(name);
    return names;  // std::map keeps them sorted
  }

  const Entry* Find(const std::string& name) const {
    auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }

  // Validates `spec` (an object with a "type", or a bare type name, which means that plugin with
  // its defaults) and returns it resolved. Problems, including an
  // unknown type (with the list of every registered name), are added to `errors`; the result is
  // then null.
  nlohmann::json Resolve(const nlohmann::json& spec, const std::string& path,
                         ConfigErrors* errors) const {
    const nlohmann::json config = Expanded(spec);
    const Entry* entry = FindForConfig(config, path, errors);
    if (entry == nullptr) return nullptr;
    const size_t before = errors->size();
    nlohmann::json resolved = entry->resolve(config, path, errors);
    return errors->size() == before ? resolved : nlohmann::json();
  }

  // Validates and builds (`spec` as for Resolve). NotFound for an unknown type, InvalidArgument for
  // a bad config; Internal, naming the plugin and `path`, for a factory that throws or returns
  // no object.
  absl::StatusOr<std::unique_ptr<Interface>> Create(const nlohmann::json& spec,
                                                    const std::string& path = "") const {
    const nlohmann::json config = Expanded(spec);
    ConfigErrors errors;
    const Entry* entry = FindForConfig(config, path, &errors);
    if (entry == nullptr) {
      const std::string message = errors.ToStatus(Interface::kCategory).message().data();
      if (config.is_object() && config.contains("type") && config["type"].is_string()) {
        return absl::NotFoundError(message);
      }
      return absl::InvalidArgumentError(message);
    }
    nlohmann::json resolved = entry->resolve(config, path, &errors);
    if (!errors.empty()) return errors.ToStatus(Interface::kCategory);
    // A user plugin's bugs end here as errors, not as std::terminate or a null dereference.
    const auto failed = [&](absl::string_view what) {
      return absl::InternalError(absl::StrCat(DisplayPath(path), ": ", Interface::kCategory, " \"",
                                              EchoValue(entry->name), "\" ", what));
    };
    absl::StatusOr<std::unique_ptr<Interface>> created;
    try {
      created = entry->create(resolved, path);
    } catch (const std::exception& e) {
      return failed(absl::StrCat("threw from its factory: ", e.what()));
    } catch (...) {
      return failed("threw from its factory (not a std::exception)");
    }
    if (created.ok() && *created == nullptr) return failed("was created as a null pointer");
    return created;
  }

 private:
  Registry() = default;

  // A bare type name ("euroc") stands for {"type": "euroc"}: the plugin with its defaults.
  static nlohmann::json Expanded(const nlohmann::json& spec) {
    return spec.is_string() ? nlohmann::json{{"type", spec}} : spec;
  }

  const Entry* FindForConfig(const nlohmann::json& config, const std::string& path,
                             ConfigErrors* errors) const {
    if (!config.is_object()) {
      errors->Add(path, absl::StrCat("expected a ", Interface::kCategory,
                                     " object with a \"type\" (or a bare type name), got ",
                                     JsonTypeName(config)));
      return nullptr;
    }
    auto type = config.find("type");
    if (type == config.end() || !type->is_string()) {
      LoadOnDemandPluginLibraries();  // so that the list is complete
      errors->Add(JoinPath(path, "type"),
                  absl::StrCat("a string naming the ", Interface::kCategory,
                               " is required (one of: ", absl::StrJoin(Names(), ", "), ")"));
      return nullptr;
    }
    const std::string name = type->get<std::string>();
    const Entry* entry = Find(name);
    // Not linked in: it may be in a plugin library loaded on demand (catalog.h).
    if (entry == nullptr && LoadOnDemandPluginLibraries()) entry = Find(name);
    if (entry == nullptr) {
      const std::string load_errors = OnDemandPluginLibraryErrors();
      std::string why_missing;
      if (!load_errors.empty()) {
        why_missing = errors->FirstMention(load_errors)
                          ? "; " + load_errors
                          : std::string("; the plugin library did not load (why: above)");
      }
      errors->Add(
          JoinPath(path, "type"),
          absl::StrCat("unknown ", Interface::kCategory, " \"", EchoValue(name), "\" (registered: ",
                       Names().empty() ? "none" : absl::StrJoin(Names(), ", "), ")", why_missing));
    }
    return entry;
  }

  std::vector<PluginInfo> Describe() const {
    std::vector<PluginInfo> out;
    for (const auto& [name, entry] : entries_) {
      out.push_back(PluginInfo{name, entry.description, entry.default_config, entry.field_docs});
    }
    return out;
  }

  std::map<std::string, Entry> entries_;
};

// A plugin's config as it sits inside another params struct (e.g. the camera model inside a
// camera): reading it resolves it through the registry, so its errors are collected with the
// parent's and the resolved config shows the plugin's defaults.
template <typename Interface>
struct PluginSpec {
  nlohmann::json config;  // resolved, includes "type"

  PluginSpec() = default;
  explicit PluginSpec(nlohmann::json c) : config(std::move(c)) {}
  std::string type() const { return config.value("type", std::string()); }
  absl::StatusOr<std::unique_ptr<Interface>> Create(const std::string& path = "") const {
    return Registry<Interface>::Get().Create(config, path);
  }
};

template <typename Interface>
struct ParamCodec<PluginSpec<Interface>> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field&,
                   PluginSpec<Interface>* out, ConfigErrors* errors) {
    nlohmann::json resolved = Registry<Interface>::Get().Resolve(j, path, errors);
    if (!resolved.is_null()) out->config = std::move(resolved);
  }
  static nlohmann::json Write(const PluginSpec<Interface>& v) { return v.config; }
};

namespace internal {

template <typename Interface, typename Plugin>
bool RegisterPlugin(const char* name, const char* description) {
  using Params = typename Plugin::Params;
  typename Registry<Interface>::Entry entry;
  entry.name = name;
  entry.description = description;
  entry.resolve = [](const nlohmann::json& config, const std::string& path,
                     ConfigErrors* errors) -> nlohmann::json {
    Params params;
    ReadParamsInto(config, path, &params, errors, {"type"});
    nlohmann::json resolved = WriteParams(params);
    resolved["type"] = config["type"];
    return resolved;
  };
  entry.create = [](const nlohmann::json& config,
                    const std::string& path) -> absl::StatusOr<std::unique_ptr<Interface>> {
    Params params;
    ConfigErrors errors;
    ReadParamsInto(config, path, &params, &errors, {"type"});
    if (errors.empty()) CheckInputFiles(&params, path, &errors);
    if (!errors.empty()) return errors.ToStatus(Interface::kCategory);
    auto plugin = Plugin::Create(params);
    // The plugin knows its parameters, not where they are in the config.
    if (!plugin.ok()) return WithPathPrefix(path, plugin.status());
    return std::unique_ptr<Interface>(std::move(plugin).value());
  };
  entry.default_config = WriteParams(Params());
  entry.default_config["type"] = name;
  entry.field_docs = FieldDocs<Params>();
  const absl::Status status = Registry<Interface>::Get().Register(std::move(entry));
  // In a library's static initialisers: LoadPluginLibrary reports it, naming the library.
  if (!status.ok() && !PluginLibraryBeingLoaded().empty()) {
    AddPluginLibraryError(std::string(status.message()));
    return false;
  }
  // A duplicate name linked in is a build mistake (two plugins under one name): stop at start-up.
  VISIM_CHECK(status.ok()) << status.message();
  return true;
}

}  // namespace internal
}  // namespace visim

#define VISIM_REGISTER_CONCAT_INNER_(a, b) a##b
#define VISIM_REGISTER_CONCAT_(a, b) VISIM_REGISTER_CONCAT_INNER_(a, b)

// Registers `Plugin` (which has `Params` and a static `Create(const Params&)`) under `name` in
// the registry of `Interface`. Place it at namespace scope in the plugin's .cc file.
#define VISIM_REGISTER_PLUGIN(Interface, Plugin, name, description)                    \
  namespace {                                                                          \
  [[maybe_unused]] const bool VISIM_REGISTER_CONCAT_(visim_registered_, __COUNTER__) = \
      ::visim::internal::RegisterPlugin<Interface, Plugin>(name, description);         \
  }

#endif  // VISIM_PLUGINS_REGISTRY_H_
