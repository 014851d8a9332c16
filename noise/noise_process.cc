#include "noise/noise_process.h"

#include "plugins/config_errors.h"

namespace visim {

absl::StatusOr<NoiseChain> NoiseChain::Create(absl::Span<const PluginSpec<NoiseProcess>> specs,
                                              const std::string& path) {
  std::vector<std::unique_ptr<NoiseProcess>> processes;
  processes.reserve(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    VISIM_ASSIGN_OR_RETURN(auto process, specs[i].Create(IndexPath(path, i)));
    processes.push_back(std::move(process));
  }
  return NoiseChain(std::move(processes));
}

nlohmann::json NoiseChain::Report(absl::Span<const PluginSpec<NoiseProcess>> specs) const {
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i < processes_.size(); ++i) {
    nlohmann::json entry = processes_[i]->Report();
    if (i < specs.size()) entry["type"] = specs[i].type();
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace visim
