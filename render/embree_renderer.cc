// "embree": camera images by ray casting the world with Intel Embree 3.
//
// Per pixel the rays are the lens model's own unprojection (render/camera_rays.h), cached per
// camera; they are cast 16 at a time (rtcIntersect16) along a row. A hit samples its surface's
// texture trilinearly at the mip level of the ray's footprint (the pixel's angle times the hit
// distance, over the cosine's square root: between the isotropic and the anisotropic extremes,
// divided by the supersampling). Rows run on a fixed set of threads (render/row_workers.h); a
// row's pixels depend on nothing but the row, so images are byte-identical for any thread count.
//
// With `depth` or `flow`, one more ray per pixel centre at the row's stamp pose gives the
// ground-truth geometry (image_renderer.h); the flow's visibility test in the next frame is an
// occlusion ray from the next camera centre to the surface point.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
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
  bool depth = false;
  bool flow = false;
  CameraEffectsParams effects;
  template <typename V>
  void Fields(V& v) {
    v("threads", threads, Field().Range(1, 256).Doc("render threads (the caller's included)"));
    v("supersampling", supersampling, Field().Range(1, 8).Doc("n x n rays per pixel"));
    v("cameras", cameras, Field().Doc("names of the cameras to render; empty: all"));
    v("background", background, Field().Range(0.0, 1.0).Doc("radiance where a ray hits nothing"));
    v("depth", depth, Field().Doc("also the z depth [m] of each pixel centre's surface point"));
    v("flow", flow,
      Field().Doc("also the optical flow [px] of each pixel centre to the camera's next frame"));
    v("effects", effects);
  }
};

constexpr int kPacket = 16;
// The flow's occlusion ray ends this fraction of the distance short of the surface point (float
// hit points sit within about 1e-6 of it relative to the distance).
constexpr float kOcclusionMargin = 1e-4f;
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

// Fills the rays of samples [k0, k0 + kPacket) of row `r` seen from `pose` (lanes past the row's
// end, and samples where the lens has no ray, get valid = 0) and returns how many lanes are in
// the row.
int FillPacket(const CameraRays& rays, int r, int k0, const Pose& pose, RTCRayHit16* packet,
               int* valid) {
  const int count = std::min(kPacket, rays.samples_per_row() - k0);
  for (int i = 0; i < kPacket; ++i) {
    const float* b = i < count ? rays.bearing(r, k0 + i) : nullptr;
    const bool has_ray = b != nullptr && (b[0] != 0.0f || b[1] != 0.0f || b[2] != 0.0f);
    valid[i] = has_ray ? -1 : 0;
    if (!has_ray) continue;
    const Eigen::Vector3f dir = pose.R_GC * Eigen::Map<const Eigen::Vector3f>(b);
    packet->ray.org_x[i] = pose.p_GC.x();
    packet->ray.org_y[i] = pose.p_GC.y();
    packet->ray.org_z[i] = pose.p_GC.z();
    packet->ray.dir_x[i] = dir.x();
    packet->ray.dir_y[i] = dir.y();
    packet->ray.dir_z[i] = dir.z();
    packet->ray.tnear[i] = 0.0f;
    packet->ray.tfar[i] = INFINITY;
    packet->ray.time[i] = 0.0f;
    packet->ray.mask[i] = 0xffffffffu;
    packet->ray.id[i] = 0;
    packet->ray.flags[i] = 0;
    packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  }
  return count;
}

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
      if (state.renders) {
        state.rays = std::make_unique<CameraRays>(*c.lens, params_.supersampling);
        // The geometry is that of the pixel centres: one ray each.
        if ((params_.depth || params_.flow) && params_.supersampling > 1) {
          state.centre_rays = std::make_unique<CameraRays>(*c.lens, 1);
        }
      }
      if (params_.flow && state.renders && c.frame_period_ns <= 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("render.flow: camera \"", c.name, "\" has no frame period to flow to"));
      }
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
    auto camera_pose = [&](TimeNs t, Pose* pose) {
      Kinematics kin;
      if (!setup_.trajectory->Evaluate(t, Derivatives::kPose, &kin)) return false;
      pose->R_GC = (kin.R_GI * camera.R_IC).cast<float>();
      pose->p_GC = (kin.p_GI + kin.R_GI * camera.p_IC).cast<float>();
      return true;
    };
    auto row_time = [&](int r, double offset_s) {
      return t_imu + static_cast<TimeNs>(
                         std::llround(((r - stamp_row) * fx.line_delay_s + offset_s) * 1e9));
    };
    for (int r = 0; r < pose_rows; ++r) {
      for (int k = 0; k < subframes; ++k) {
        const double sub_s = fx.exposure_s * ((k + 0.5) / subframes - 0.5);
        if (!camera_pose(row_time(r, sub_s), &poses_[static_cast<size_t>(r) * subframes + k])) {
          return false;
        }
      }
    }
    // The geometry's poses: each row's stamp, and (flow) the same row in the next frame. A next
    // frame past the trajectory's end has no flow (all NaN) rather than ending the camera.
    const bool geometry = params_.depth || params_.flow;
    bool has_next = params_.flow;
    if (geometry) {
      stamp_poses_.resize(pose_rows);
      next_poses_.resize(params_.flow ? pose_rows : 0);
      for (int r = 0; r < pose_rows; ++r) {
        if (!camera_pose(row_time(r, 0.0), &stamp_poses_[r])) return false;
        if (has_next) {
          has_next = camera_pose(row_time(r, 1e-9 * static_cast<double>(camera.frame_period_ns)),
                                 &next_poses_[r]);
        }
      }
    }
    const size_t pixels = static_cast<size_t>(w) * h;
    out->depth_m.assign(params_.depth ? pixels : 0, 0.0f);
    out->flow_px.assign(params_.flow ? 2 * pixels : 0, std::numeric_limits<float>::quiet_NaN());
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
        if (geometry) {
          const int pose_row = rolling ? r : 0;
          GeometryRow(state.centre_rays != nullptr ? *state.centre_rays : rays, *camera.lens, r,
                      stamp_poses_[pose_row], has_next ? &next_poses_[pose_row] : nullptr, out);
        }
      }
    });
    return true;
  }

 private:
  struct CameraState {
    bool renders = false;
    std::unique_ptr<CameraRays> rays;
    std::unique_ptr<CameraRays> centre_rays;  // for the geometry with supersampling; else `rays`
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
      const int count = FillPacket(rays, r, k0, pose, &packet, valid);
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

  // Depth and flow of row `r`'s pixel centres (`rays` has one sample per pixel) seen from
  // `stamp`; the flow to `next` (null: no next frame, the flow stays NaN).
  void GeometryRow(const CameraRays& rays, const CameraModel& lens, int r, const Pose& stamp,
                   const Pose* next, RenderedImage* out) const {
    const int w = rays.width();
    float* depth =
        out->depth_m.empty() ? nullptr : out->depth_m.data() + static_cast<size_t>(r) * w;
    float* flow =
        out->flow_px.empty() ? nullptr : out->flow_px.data() + 2 * static_cast<size_t>(r) * w;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 packet;
    alignas(64) RTCRay16 occlusion;
    alignas(64) int valid[kPacket];
    alignas(64) int visible[kPacket];
    Eigen::Vector2d uv_next[kPacket];
    for (int c0 = 0; c0 < w; c0 += kPacket) {
      const int count = FillPacket(rays, r, c0, stamp, &packet, valid);
      rtcIntersect16(valid, scene_->scene(), &context, &packet);
      for (int i = 0; i < kPacket; ++i) {
        visible[i] = 0;
        if (i >= count || valid[i] == 0 || packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
          continue;
        }
        const float range = packet.ray.tfar[i];
        // The bearing is a unit vector in C, so the hit's z in C is the range times its z.
        if (depth != nullptr) depth[c0 + i] = range * rays.bearing(r, c0 + i)[2];
        if (flow == nullptr || next == nullptr) continue;
        const Eigen::Vector3f p_G(packet.ray.org_x[i] + range * packet.ray.dir_x[i],
                                  packet.ray.org_y[i] + range * packet.ray.dir_y[i],
                                  packet.ray.org_z[i] + range * packet.ray.dir_z[i]);
        const Eigen::Vector3f to_point = p_G - next->p_GC;
        const Eigen::Vector3d p_C_next = (next->R_GC.transpose() * to_point).cast<double>();
        if (!lens.Project(p_C_next, &uv_next[i])) continue;
        // Hidden in the next frame when something lies between that camera and the point; the
        // ray stops just short of the point so that its own surface does not count.
        const float distance = to_point.norm();
        if (!(distance > 0.0f)) continue;
        visible[i] = -1;
        occlusion.org_x[i] = next->p_GC.x();
        occlusion.org_y[i] = next->p_GC.y();
        occlusion.org_z[i] = next->p_GC.z();
        occlusion.dir_x[i] = to_point.x() / distance;
        occlusion.dir_y[i] = to_point.y() / distance;
        occlusion.dir_z[i] = to_point.z() / distance;
        occlusion.tnear[i] = 0.0f;
        occlusion.tfar[i] = distance * (1.0f - kOcclusionMargin);
        occlusion.time[i] = 0.0f;
        occlusion.mask[i] = 0xffffffffu;
        occlusion.id[i] = 0;
        occlusion.flags[i] = 0;
      }
      if (flow == nullptr || next == nullptr) continue;
      rtcOccluded16(visible, scene_->scene(), &context, &occlusion);
      for (int i = 0; i < count; ++i) {
        // rtcOccluded16 sets tfar to -inf where the ray hits something.
        if (visible[i] == 0 || occlusion.tfar[i] < 0.0f) continue;
        const int c = c0 + i;
        flow[2 * c] = static_cast<float>(uv_next[i].x() - c);
        flow[2 * c + 1] = static_cast<float>(uv_next[i].y() - r);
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
  std::vector<Pose> stamp_poses_, next_poses_;  // per pose row: the geometry's poses
  std::vector<std::vector<float>> scratch_;
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::ImageRenderer, visim::EmbreeRenderer, "embree",
                      "ray casting with Intel Embree 3 through each camera's own lens model");
