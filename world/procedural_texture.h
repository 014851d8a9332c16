#ifndef VISIM_WORLD_PROCEDURAL_TEXTURE_H_
#define VISIM_WORLD_PROCEDURAL_TEXTURE_H_

// Seeded procedural textures for the built-in worlds, with corners and edges at every scale so
// that a feature detector finds something at any viewing distance:
// - "noise":   multi-scale value noise (octaves from 1 m down to 4 texels, equal amplitudes);
// - "checker": a checkerboard of `checker_m` squares;
// - "blobs":   random rectangles and disks of random grey, sizes from 0.8 m down to 4 texels;
// - "mixed":   noise with blobs painted over it, modulated by the checkerboard (the default).
// The texels of a surface are a pure function of (seed, surface name, size): deterministic on
// every platform (integer hashing and float arithmetic without library functions).

#include <cstdint>
#include <string>
#include <vector>

#include "plugins/params.h"

namespace visim {

struct ProceduralTextureParams {
  std::string pattern = "mixed";
  double texels_per_m = 100.0;
  double checker_m = 0.5;
  template <typename V>
  void Fields(V& v) {
    v("pattern", pattern, Field().OneOf({"mixed", "noise", "checker", "blobs"}));
    v("texels_per_m", texels_per_m,
      Field().Range(1.0, 2000.0).Doc("texture resolution on the surfaces [1/m]"));
    v("checker_m", checker_m, Field().Positive().Doc("checkerboard square [m]"));
  }
};

// The texels (row-major, width x height) of a surface `width / texels_per_m` by
// `height / texels_per_m` metres.
std::vector<uint8_t> MakeProceduralTexture(const ProceduralTextureParams& params, uint64_t seed,
                                           const std::string& surface_name, int width, int height);

}  // namespace visim

#endif  // VISIM_WORLD_PROCEDURAL_TEXTURE_H_
