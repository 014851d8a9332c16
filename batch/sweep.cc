#include "batch/sweep.h"

#include <set>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/json_file.h"
#include "plugins/config_errors.h"

namespace visim::batch {
namespace {

bool IsFolderName(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

// A name the tools' own files beside the settings' folders could have: monte_carlo's
// batch_plan.json, sweep_summary.json, .monte_carlo.lock, slurm/ and shared/, the report's
// report.md, report.csv and plots. A setting of that name would collide with them after its runs
// were made.
bool IsReservedName(const std::string& name) {
  if (name[0] == '.' || name == "slurm" || name == "shared") return true;
  for (const char* ending : {".json", ".csv", ".md", ".png", ".txt", ".lock"}) {
    if (absl::EndsWith(name, ending)) return true;
  }
  return false;
}

}  // namespace

absl::StatusOr<std::vector<SweepSetting>> ParseSweep(const nlohmann::json& sweep,
                                                     const std::string& source) {
  ConfigErrors errors;
  std::vector<SweepSetting> settings;
  if (!sweep.is_array()) {
    errors.Add("", "a sweep is a JSON array of merge-patch objects");
    return errors.ToStatus(source);
  }
  if (sweep.empty()) errors.Add("", "the sweep is empty");
  std::set<std::string> names;
  for (size_t i = 0; i < sweep.size(); ++i) {
    const nlohmann::json& entry = sweep[i];
    const std::string path = absl::StrCat("[", i, "]");
    if (!entry.is_object()) {
      errors.Add(path, "expected an object (a merge patch or {\"name\", \"patch\"})");
      continue;
    }
    SweepSetting setting;
    setting.name = absl::StrFormat("setting_%03d", i);
    if (entry.contains("patch")) {
      // The named form; no scene has a top-level "patch" key, so this is unambiguous.
      for (auto it = entry.begin(); it != entry.end(); ++it) {
        if (it.key() != "name" && it.key() != "patch") {
          errors.Add(absl::StrCat(path, ".", it.key()),
                     "unknown key (a named sweep entry has only \"name\" and \"patch\")");
        }
      }
      if (!entry["patch"].is_object()) {
        errors.Add(path + ".patch", "expected an object");
      } else {
        setting.patch = entry["patch"];
      }
      if (entry.contains("name")) {
        if (!entry["name"].is_string() || !IsFolderName(entry["name"].get<std::string>())) {
          errors.Add(path + ".name",
                     "expected a string of letters, digits, '_', '-' or '.' (it names a folder)");
        } else if (IsReservedName(entry["name"].get<std::string>())) {
          errors.Add(
              path + ".name",
              absl::StrCat("\"", entry["name"].get<std::string>(),
                           "\" could collide with the tools' own files beside the settings' "
                           "folders: a name may not be slurm or shared, start with '.' or end "
                           "in .json, .csv, .md, .png, .txt or .lock"));
        } else {
          setting.name = entry["name"].get<std::string>();
        }
      }
    } else {
      setting.patch = entry;
    }
    if (!names.insert(setting.name).second) {
      errors.Add(path + ".name", absl::StrCat("duplicate setting name \"", setting.name, "\""));
    }
    settings.push_back(std::move(setting));
  }
  if (!errors.empty()) return errors.ToStatus(source);
  return settings;
}

absl::StatusOr<std::vector<SweepSetting>> ReadSweepFile(const std::string& path) {
  absl::StatusOr<nlohmann::json> sweep = ReadJsonFile(path);
  if (!sweep.ok()) return sweep.status();
  return ParseSweep(*sweep, path);
}

nlohmann::json ApplyMergePatch(const nlohmann::json& scene, const nlohmann::json& patch) {
  nlohmann::json merged = scene;
  merged.merge_patch(patch);
  return merged;
}

bool PatchSets(const nlohmann::json& patch, absl::string_view path) {
  const nlohmann::json* at = &patch;
  while (!path.empty()) {
    // A patch that is not an object here replaces the whole value (RFC 7386).
    if (!at->is_object()) return true;
    const size_t end = path.find_first_of(".[");
    const std::string key(path.substr(0, end));
    const auto member = at->find(key);
    if (member == at->end()) return false;
    at = &*member;
    if (end == absl::string_view::npos) break;
    if (path[end] == '[') return !at->is_object();  // an index into what the patch gives
    path.remove_prefix(end + 1);
  }
  // An object merges into the scene's (which keeps its other members and its line).
  return !at->is_object();
}

}  // namespace visim::batch
