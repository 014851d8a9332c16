#include "render/camera_effects.h"

#include "absl/strings/str_cat.h"

namespace visim {

void CameraEffectsParams::Validate(const std::string& path, ConfigErrors* errors) const {
  if (bits != 8 && bits != 16) {
    errors->Add(JoinPath(path, "bits"), absl::StrCat("must be 8 or 16, got ", bits));
  }
}

}  // namespace visim
