#include "noise/chain_densities.h"

#include <cmath>
#include <string>

#include "noise/units.h"
#include "plugins/params.h"

namespace visim {
namespace {

// The SI density of one process config under the noise library's own key rules; its other keys
// are not looked at.
template <typename Keys>
double DensityOf(const nlohmann::json& process) {
  Keys keys;
  ConfigErrors ignored;
  ReadParamsInto(process, "", &keys, &ignored);
  return keys.Si("", nullptr);
}

}  // namespace

NoiseDensities ChainDensities(const nlohmann::json& chain) {
  double white2 = 0.0, walk2 = 0.0;
  if (chain.is_array()) {
    for (const nlohmann::json& process : chain) {
      if (!process.is_object()) continue;
      const std::string type = process.value("type", std::string());
      if (type == "openvins" || type == "white") {
        const double white = DensityOf<WhiteDensityKeys>(process);
        white2 += white * white;
      }
      if (type == "openvins" || type == "random_walk") {
        const double walk = DensityOf<RandomWalkKeys>(process);
        walk2 += walk * walk;
      }
    }
  }
  return {std::sqrt(white2), std::sqrt(walk2)};
}

}  // namespace visim
