#ifndef VISIM_PLUGINS_CONFIG_ERRORS_H_
#define VISIM_PLUGINS_CONFIG_ERRORS_H_

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "base/input_file.h"

namespace visim {

// Where the value at a config path was given, for an error about it: "line 12" in a JSON file
// (JsonLines::Describe), "given at estimator_config.yaml:127: sim_freq_imu" for an imported
// scene; "" when that is not known.
using PathLocator = std::function<std::string(absl::string_view path)>;

// Collects every problem found in one pass over a configuration, so a user can fix them all at
// once. Each entry names the JSON path it concerns (`cameras[1].model.fx`).
class ConfigErrors {
 public:
  struct Entry {
    std::string path;
    std::string message;
  };

  void Add(absl::string_view path, absl::string_view message);

  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  // True the first time `note` is passed for this config: a long explanation shared by several
  // entries (why a plugin library did not load) is then given in full once.
  bool FirstMention(const std::string& note) { return mentioned_.insert(note).second; }

  // In the order found.
  const std::vector<Entry>& entries() const { return entries_; }

  // OK when empty; otherwise InvalidArgument listing every entry as "path: message", introduced
  // by `context` (usually the file name), each followed by where its value was given, in
  // parentheses, when `locate` knows.
  absl::Status ToStatus(absl::string_view context, const PathLocator& locate = nullptr) const;

  // The folder that relative input paths (fields declared Field().InputPath()) are read against
  // while this config is read; empty keeps them as given. It travels with the errors because
  // every reader of a config, each field and each nested plugin, is handed this one object.
  void set_input_folder(std::string folder) { input_folder_ = std::move(folder); }
  const std::string& input_folder() const { return input_folder_; }

  // Every input path read with this config (fields declared Field().InputPath()), resolved, at
  // its JSON path: the files a run of it reads, which its output folder must not hold.
  void AddInput(InputFileRef input) { inputs_.push_back(std::move(input)); }
  const std::vector<InputFileRef>& inputs() const { return inputs_; }

 private:
  std::vector<Entry> entries_;
  std::set<std::string> mentioned_;
  std::string input_folder_;
  std::vector<InputFileRef> inputs_;
};

// `JoinPath("cameras[1]", "model")` is "cameras[1].model"; an empty parent gives the key alone.
std::string JoinPath(absl::string_view parent, absl::string_view key);
// `IndexPath("cameras", 1)` is "cameras[1]".
std::string IndexPath(absl::string_view parent, size_t index);
// The path as shown in messages: "(root)" for the empty path.
std::string DisplayPath(absl::string_view path);
// `status` with "<path>: " (or "<path> (<what>): ") before its message, for an error from code
// that does not know where its config sits (a plugin's Create, an output's Close); unchanged if
// OK, if `path` is empty or if the message already starts with `path`.
absl::Status WithPathPrefix(absl::string_view path, const absl::Status& status,
                            absl::string_view what = "");

}  // namespace visim

#endif  // VISIM_PLUGINS_CONFIG_ERRORS_H_
