// "embree": camera images by ray casting the world with Intel Embree 3.
//
// Per pixel the rays are the lens model's own unprojection (render/camera_rays.h), cached per
// camera; they are cast 16 at a time (rtcIntersect16) along a row. A hit samples its surface's
// texture trilinearly at the mip level of the ray's footprint (the pixel's angle times the hit
// distance, over the cosine's square root: between the isotropic and the anisotropic extremes,
// divided by the supersampling). Rows run on a fixed set of threads (render/row_workers.h); a
// row's pixels depend on nothing but the row, so images are byte-identical for any thread count.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "embree3/rtcore.h"
#include "noise/random_stream.h"
#include "plugins/registry.h"
#include "render/camera_effects.h"
#include "render/camera_rays.h"
#include "render/embree_scene.h"
#include "render/image_renderer.h"
#include "render/row_workers.h"

namespace visim {
namespace {

struct EmbreeRendererParams {
  int threads = 2;
  int supersampling = 1;
  std::vector<std::string> cameras;
  double background = 0.0;
  CameraEffectsParams effects;
  template <typename V>
  void Fields(V& v) {
    v("threads", threads, Field().Range(1, 256).Doc("render threads (the caller's included)"));
    v("supersampling", supersampling, Field().Range(1, 8).Doc("n x n rays per pixel"));
    v("cameras", cameras, Field().Doc("names of the cameras to render; empty: all"));
    v("background", background, Field().Range(0.0, 1.0).Doc("radiance where a ray hits nothing"));
    v("effects", effects);
  }
};

constexpr int kPacket = 16;
constexpr int kRowBlock = 4;

// log2(x) for x >= 1 to about 0.01 (a mip level needs no more): the float's exponent plus a
// quadratic in its mantissa. Integer and float arithmetic only, so the same on every machine.
inline float MipLevelOf(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  const float exponent = static_cast<float>(static_cast<int>(bits >> 23) - 127);
  bits = (bits & 0x007fffffu) | 0x3f800000u;
  float m;
  std::memcpy(&m, &bits, sizeof(m));
  m -= 1.0f;  // in [0, 1)
  return exponent + m * (1.3465f - 0.3465f * m);
}

struct Pose {
  Eigen::Matrix3f R_GC;
  Eigen::Vector3f p_GC;
};

class EmbreeRenderer : public ImageRenderer {
 public:
  using Params = EmbreeRendererParams;
  static absl::StatusOr<std::unique_ptr<EmbreeRenderer>> Create(const Params& params) {
    return std::unique_ptr<EmbreeRenderer>(new EmbreeRenderer(params));
  }

  absl::Status Prepare(const RenderSetup& setup) override {
    VISIM_CHECK(setup.world != nullptr && setup.trajectory != nullptr);
    setup_ = setup;
    for (const std::string& name : params_.cameras) {
      bool found = false;
      for (const RenderCamera& c : setup.cameras) found |= c.name == name;
      if (!found) {
        std::vector<std::string> names;
        for (const RenderCamera& c : setup.cameras) names.push_back(c.name);
        return absl::InvalidArgumentError(absl::StrCat("render.cameras: no camera \"", name,
                                                       "\" (cameras: ", absl::StrJoin(names, ", "),
                                                       ")"));
      }
    }
    VISIM_ASSIGN_OR_RETURN(scene_, EmbreeScene::Create(*setup.world, params_.threads));
    cameras_.clear();
    for (const RenderCamera& c : setup.cameras) {
      CameraState state;
      state.renders = params_.cameras.empty() ||
                      std::find(params_.cameras.begin(), params_.cameras.end(), c.name) !=
                          params_.cameras.end();
      if (state.renders) state.rays = std::make_unique<CameraRays>(*c.lens, params_.supersampling);
      state.noise = RandomStream(setup.seed, c.name + "/image_noise");
      cameras_.push_back(std::move(state));
    }
    workers_ = std::make_unique<RowWorkers>(params_.threads);
    return absl::OkStatus();
  }

  bool Renders(int cam) const override { return cameras_[cam].renders; }

  bool Render(int cam, TimeNs t_imu, RenderedImage* out) override {
    CameraState& state = cameras_[cam];
    VISIM_CHECK(state.renders) << "camera " << cam << " is not rendered";
    const CameraRays& rays = *state.rays;
    const CameraEffectsParams& fx = params_.effects;
    const int w = rays.width(), h = rays.height();
    const int subframes = fx.effective_subframes();
    const bool rolling = fx.line_delay_s > 0.0;
    const double stamp_row = fx.stamp_row == "first" ? 0.0 : 0.5 * (h - 1);
    // Poses per (row, sub-frame): one set shared by every row with a global shutter.
    const int pose_rows = rolling ? h : 1;
    poses_.resize(static_cast<size_t>(pose_rows) * subframes);
    const RenderCamera& camera = setup_.cameras[cam];
    for (int r = 0; r < pose_rows; ++r) {
      const double row_offset_s = (r - stamp_row) * fx.line_delay_s;
      for (int k = 0; k < subframes; ++k) {
        const double sub_s = fx.exposure_s * ((k + 0.5) / subframes - 0.5);
        const TimeNs t = t_imu + static_cast<TimeNs>(std::llround((row_offset_s + sub_s) * 1e9));
        Kinematics kin;
        if (!setup_.trajectory->Evaluate(t, Derivatives::kPose, &kin)) return false;
        Pose& pose = poses_[static_cast<size_t>(r) * subframes + k];
        pose.R_GC = (kin.R_GI * camera.R_IC).cast<float>();
        pose.p_GC = (kin.p_GI + kin.R_GI * camera.p_IC).cast<float>();
      }
    }
    out->width = w;
    out->height = h;
    out->bits = fx.bits;
    out->linear.resize(static_cast<size_t>(w) * h);
    out->pixels.resize(out->stride_bytes() * h);
    const uint64_t noise_key = fx.has_noise() ? state.noise.NextU64() : 0;
    scratch_.resize(workers_->threads());
    workers_->Run(h, kRowBlock, [&](int worker, int r0, int r1) {
      std::vector<float>& accum = scratch_[worker];
      accum.resize(w);
      for (int r = r0; r < r1; ++r) {
        std::fill(accum.begin(), accum.end(), 0.0f);
        for (int k = 0; k < subframes; ++k) {
          RenderRow(rays, r, poses_[static_cast<size_t>(rolling ? r : 0) * subframes + k],
                    accum.data());
        }
        const float scale = 1.0f / static_cast<float>(subframes * rays.samples_per_pixel());
        float* linear = out->linear.data() + static_cast<size_t>(r) * w;
        for (int c = 0; c < w; ++c) linear[c] = accum[c] * scale;
        ApplySensor(rays, r, linear, noise_key, out);
      }
    });
    return true;
  }

 private:
  struct CameraState {
    bool renders = false;
    std::unique_ptr<CameraRays> rays;
    RandomStream noise{0, ""};
  };

  explicit EmbreeRenderer(const Params& params) : params_(params) {}

  // Adds the radiance of every sample of row `r`, seen from `pose`, to accum[pixel].
  void RenderRow(const CameraRays& rays, int r, const Pose& pose, float* accum) const {
    const World& world = *setup_.world;
    const int spp = rays.samples_per_pixel(), n = params_.supersampling;
    const int samples = rays.samples_per_row();
    const float background = static_cast<float>(params_.background);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[kPacket];
    for (int k0 = 0; k0 < samples; k0 += kPacket) {
      const int count = std::min(kPacket, samples - k0);
      for (int i = 0; i < kPacket; ++i) {
        const float* b = i < count ? rays.bearing(r, k0 + i) : nullptr;
        const bool has_ray = b != nullptr && (b[0] != 0.0f || b[1] != 0.0f || b[2] != 0.0f);
        valid[i] = has_ray ? -1 : 0;
        if (!has_ray) continue;
        const Eigen::Vector3f dir = pose.R_GC * Eigen::Map<const Eigen::Vector3f>(b);
        packet.ray.org_x[i] = pose.p_GC.x();
        packet.ray.org_y[i] = pose.p_GC.y();
        packet.ray.org_z[i] = pose.p_GC.z();
        packet.ray.dir_x[i] = dir.x();
        packet.ray.dir_y[i] = dir.y();
        packet.ray.dir_z[i] = dir.z();
        packet.ray.tnear[i] = 0.0f;
        packet.ray.tfar[i] = INFINITY;
        packet.ray.time[i] = 0.0f;
        packet.ray.mask[i] = 0xffffffffu;
        packet.ray.id[i] = 0;
        packet.ray.flags[i] = 0;
        packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene_->scene(), &context, &packet);
      for (int i = 0; i < count; ++i) {
        const int pixel = (k0 + i) / spp;
        if (valid[i] == 0) continue;  // no ray: black
        const unsigned geom = packet.hit.geomID[i];
        if (geom == RTC_INVALID_GEOMETRY_ID) {
          accum[pixel] += background;
          continue;
        }
        const unsigned prim = packet.hit.primID[i];
        const Surface& surface = world.surfaces()[geom];
        const float u = packet.hit.u[i], v = packet.hit.v[i];
        const auto& st = surface.st[prim];
        const float s = (1.0f - u - v) * st[0].x() + u * st[1].x() + v * st[2].x();
        const float t = (1.0f - u - v) * st[0].y() + u * st[1].y() + v * st[2].y();
        const Eigen::Vector3f& normal = scene_->normal(geom, prim);
        const float cosine =
            std::abs(normal.x() * packet.ray.dir_x[i] + normal.y() * packet.ray.dir_y[i] +
                     normal.z() * packet.ray.dir_z[i]);
        const float footprint_m = packet.ray.tfar[i] * rays.pixel_angle(pixel, r) /
                                  (static_cast<float>(n) * std::sqrt(std::max(cosine, 1e-3f)));
        const float texels = footprint_m * world.TexelsPerMetre(geom, prim);
        const float lod = texels > 1.0f ? MipLevelOf(texels) : 0.0f;
        accum[pixel] += world.textures()[surface.texture].Sample(s, t, lod);
      }
    }
  }

  // Vignetting, gain, noise, response and quantisation of row `r` (see camera_effects.h).
  void ApplySensor(const CameraRays& rays, int r, const float* linear, uint64_t noise_key,
                   RenderedImage* out) const {
    const CameraEffectsParams& fx = params_.effects;
    const int w = rays.width();
    const double full_well = fx.full_well_electrons;
    const double max_value = fx.bits == 16 ? 65535.0 : 255.0;
    std::optional<RandomStream> noise;
    if (fx.has_noise()) noise.emplace(noise_key, absl::StrCat("row", r));
    uint8_t* row8 = out->pixels.data() + out->stride_bytes() * r;
    uint16_t* row16 = reinterpret_cast<uint16_t*>(row8);
    for (int c = 0; c < w; ++c) {
      double e = linear[c] * (1.0 - fx.vignetting * rays.radius2(c, r)) * fx.gain * full_well;
      if (noise.has_value()) {
        if (fx.shot_noise) e += std::sqrt(std::max(e, 0.0)) * noise->Normal();
        if (fx.read_noise_electrons > 0.0) e += fx.read_noise_electrons * noise->Normal();
      }
      double value = std::clamp(e / full_well, 0.0, 1.0);
      if (fx.gamma != 1.0) value = std::pow(value, 1.0 / fx.gamma);
      const double q = std::floor(value * max_value + 0.5);
      if (fx.bits == 16) {
        row16[c] = static_cast<uint16_t>(q);
      } else {
        row8[c] = static_cast<uint8_t>(q);
      }
    }
  }

  Params params_;
  RenderSetup setup_;
  std::unique_ptr<EmbreeScene> scene_;
  std::vector<CameraState> cameras_;
  std::unique_ptr<RowWorkers> workers_;
  std::vector<Pose> poses_;
  std::vector<std::vector<float>> scratch_;
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::ImageRenderer, visim::EmbreeRenderer, "embree",
                      "ray casting with Intel Embree 3 through each camera's own lens model");
