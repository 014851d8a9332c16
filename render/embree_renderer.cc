// "embree": camera images by ray casting the world with Intel Embree 3.
//
// Per pixel the rays are the lens model's own unprojection (render/camera_rays.h), cached per
// camera; they are cast 16 at a time (rtcIntersect16) along a row. A hit samples its surface's
// texture trilinearly at the mip level of the ray's footprint (the pixel's angle times the hit
// distance, over the cosine's square root: between the isotropic and the anisotropic extremes,
// divided by the supersampling). With AVX2, a packet's hits on one surface are shaded eight at a
// time (gathers from per-triangle tables, Texture::SampleAvx2) with the scalar code's operations
// in the scalar code's order, so images have the same bits either way. A world of at most 16
// rectangles (the built-in boxes) is intersected analytically instead of by Embree
// (render/rectangle_caster.h), unless `intersection` is "embree". Rows run on a fixed set of
// threads (render/row_workers.h); a row's pixels depend on nothing but the row, so images are
// byte-identical for any thread count.
//
// With `depth` or `flow`, one more ray per pixel centre at the row's stamp pose gives the
// ground-truth geometry (image_renderer.h); the flow's visibility test in the next frame is an
// occlusion ray from the next camera centre to the surface point (with a rolling shutter, the
// centre at the time of the next frame's row the point lands on).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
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
#include "render/rectangle_caster.h"
#include "render/row_workers.h"
#include "simd/isa.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace visim {
namespace {

struct EmbreeRendererParams {
  int threads = 2;
  int supersampling = 1;
  std::vector<std::string> cameras;
  double background = 0.0;
  bool depth = false;
  bool flow = false;
  std::string intersection = "auto";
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
    v("intersection", intersection,
      Field()
          .OneOf({"auto", "embree"})
          .Doc("auto: worlds of at most 16 rectangles (the built-in boxes) are intersected "
               "analytically, others with Embree; embree: always Embree"));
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

// The next frame's camera pose at a fractional row y, for the flow of a rolling shutter, whose
// rows see a point at the time of the row it lands on. Within the image it interpolates the
// poses of the rows on either side (one line delay apart, tens of microseconds, over which the
// linear blend is exact to float precision); beyond it, it asks `exact` (the trajectory).
struct NextFrameRows {
  const Pose* rows = nullptr;  // one per image row
  int height = 0;
  std::function<bool(double y, Pose* pose)> exact;

  bool At(double y, Pose* pose) const {
    if (!(y >= 0.0 && y <= height - 1)) return exact(y, pose);
    const int r = std::min(static_cast<int>(y), std::max(0, height - 2));
    const float f = static_cast<float>(y - r);
    const Pose& a = rows[r];
    const Pose& b = rows[std::min(r + 1, height - 1)];
    pose->R_GC = a.R_GC + f * (b.R_GC - a.R_GC);
    pose->p_GC = a.p_GC + f * (b.p_GC - a.p_GC);
    return true;
  }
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

// What shading reads of one surface's triangles, one array per field for the lanes' gathers.
struct ShadingTable {
  std::vector<float> s0, t0, s1, t1, s2, t2;  // texture coordinates of the three corners
  std::vector<float> nx, ny, nz;              // unit normal
  std::vector<float> texels_per_metre;
};

// The mip level of a hit at `range` [m] through a pixel of `pixel_angle` [rad], `cosine` off
// the surface normal, on a texture of `tpm` texels per metre (LodAvx2: the same bits).
inline float LodScalar(float range, float pixel_angle, float cosine, float tpm,
                       float supersampling) {
  const float footprint_m =
      range * pixel_angle / (supersampling * std::sqrt(std::max(cosine, 1e-3f)));
  const float texels = footprint_m * tpm;
  return texels > 1.0f ? MipLevelOf(texels) : 0.0f;
}

#if defined(__x86_64__) || defined(__i386__)
__attribute__((target("avx2"))) inline __m256 LodAvx2(__m256 range, __m256 pixel_angle,
                                                      __m256 cosine, __m256 tpm,
                                                      float supersampling) {
  const __m256 footprint_m =
      _mm256_div_ps(_mm256_mul_ps(range, pixel_angle),
                    _mm256_mul_ps(_mm256_set1_ps(supersampling),
                                  _mm256_sqrt_ps(_mm256_max_ps(cosine, _mm256_set1_ps(1e-3f)))));
  const __m256 texels = _mm256_mul_ps(footprint_m, tpm);
  // MipLevelOf, lane by lane.
  const __m256i bits = _mm256_castps_si256(texels);
  const __m256 exponent =
      _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(127)));
  const __m256 m = _mm256_sub_ps(
      _mm256_castsi256_ps(_mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi32(0x007fffff)),
                                          _mm256_set1_epi32(0x3f800000))),
      _mm256_set1_ps(1.0f));
  const __m256 level = _mm256_add_ps(
      exponent, _mm256_mul_ps(m, _mm256_sub_ps(_mm256_set1_ps(1.3465f),
                                               _mm256_mul_ps(_mm256_set1_ps(0.3465f), m))));
  return _mm256_and_ps(level, _mm256_cmp_ps(texels, _mm256_set1_ps(1.0f), _CMP_GT_OQ));
}
#endif

// The inputs of one ray's shading, and its texture coordinates and mip level (ShadeScalar and
// ShadeLanesAvx2 compute the same bits).
struct ShadeInputs {
  float u, v, s0, t0, s1, t1, s2, t2, nx, ny, nz, dx, dy, dz, range, pixel_angle, tpm;
};

inline void ShadeScalar(const ShadeInputs& in, float supersampling, float* s, float* t,
                        float* lod) {
  *s = (1.0f - in.u - in.v) * in.s0 + in.u * in.s1 + in.v * in.s2;
  *t = (1.0f - in.u - in.v) * in.t0 + in.u * in.t1 + in.v * in.t2;
  const float cosine = std::abs(in.nx * in.dx + in.ny * in.dy + in.nz * in.dz);
  *lod = LodScalar(in.range, in.pixel_angle, cosine, in.tpm, supersampling);
}

#if defined(__x86_64__) || defined(__i386__)
// ShadeScalar for lanes [8 * half, 8 * half + 8) of a packet whose `lane_mask` lanes hit the
// surface of `table` (at least one of these eight); `pixel_index` is each lane's pixel in the
// row. Other lanes get lod 0 and some s, t.
__attribute__((target("avx2"))) void ShadeLanesAvx2(const RTCRayHit16& packet, int half,
                                                    unsigned lane_mask, const ShadingTable& table,
                                                    const float* pixel_angle,
                                                    const int* pixel_index, float supersampling,
                                                    float* s_out, float* t_out, float* lod_out) {
  const int o = 8 * half;
  const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256i active = _mm256_cmpeq_epi32(
      _mm256_and_si256(_mm256_set1_epi32(static_cast<int>((lane_mask >> o) & 0xffu)), bit), bit);
  // Inactive lanes read triangle 0.
  const __m256 on = _mm256_castsi256_ps(active);
  const __m256i prim = _mm256_and_si256(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(packet.hit.primID + o)), active);
  const __m256 u = _mm256_and_ps(_mm256_loadu_ps(packet.hit.u + o), on);
  const __m256 v = _mm256_and_ps(_mm256_loadu_ps(packet.hit.v + o), on);
  const __m256 w = _mm256_sub_ps(_mm256_sub_ps(_mm256_set1_ps(1.0f), u), v);
  // Neighbouring rays mostly hit one triangle: then one broadcast per field instead of a gather.
  const unsigned lanes8 = (lane_mask >> o) & 0xffu;
  const uint32_t first_prim = packet.hit.primID[o + __builtin_ctz(lanes8)];
  const unsigned same = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(
      _mm256_cmpeq_epi32(prim, _mm256_set1_epi32(static_cast<int>(first_prim))))));
  const bool one_triangle = (same | ~lanes8 | 0xffffff00u) == 0xffffffffu;
#define VISIM_GATHER(field)                               \
  (one_triangle ? _mm256_set1_ps(table.field[first_prim]) \
                : _mm256_i32gather_ps(table.field.data(), prim, 4))
#define VISIM_INTERPOLATE(a0, a1, a2)                                                        \
  _mm256_add_ps(                                                                             \
      _mm256_add_ps(_mm256_mul_ps(w, VISIM_GATHER(a0)), _mm256_mul_ps(u, VISIM_GATHER(a1))), \
      _mm256_mul_ps(v, VISIM_GATHER(a2)))
  _mm256_storeu_ps(s_out, VISIM_INTERPOLATE(s0, s1, s2));
  _mm256_storeu_ps(t_out, VISIM_INTERPOLATE(t0, t1, t2));
  const __m256 dot = _mm256_add_ps(
      _mm256_add_ps(_mm256_mul_ps(VISIM_GATHER(nx), _mm256_loadu_ps(packet.ray.dir_x + o)),
                    _mm256_mul_ps(VISIM_GATHER(ny), _mm256_loadu_ps(packet.ray.dir_y + o))),
      _mm256_mul_ps(VISIM_GATHER(nz), _mm256_loadu_ps(packet.ray.dir_z + o)));
  const __m256 cosine = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), dot);
  const __m256 angle = _mm256_i32gather_ps(
      pixel_angle, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pixel_index + o)), 4);
  const __m256 range = _mm256_and_ps(_mm256_loadu_ps(packet.ray.tfar + o), on);
  const __m256 lod = LodAvx2(range, angle, cosine, VISIM_GATHER(texels_per_metre), supersampling);
  _mm256_storeu_ps(lod_out, _mm256_and_ps(lod, on));
#undef VISIM_INTERPOLATE
#undef VISIM_GATHER
}
#endif

#if defined(__x86_64__) || defined(__i386__)
// LodScalar for lanes [o, o + 8) of rectangle hits (0 where nothing is hit).
__attribute__((target("avx2"))) void RectangleLodLanesAvx2(
    const RectangleHits& hits, int o, const float* pixel_angle, const int* pixel_index,
    float supersampling, const float* surface_texels_per_metre, float* lod_out) {
  const __m256i surface = _mm256_load_si256(reinterpret_cast<const __m256i*>(hits.surface + o));
  const __m256i hit = _mm256_cmpgt_epi32(surface, _mm256_set1_epi32(-1));
  const __m256 tpm =
      _mm256_i32gather_ps(surface_texels_per_metre, _mm256_and_si256(surface, hit), 4);
  const __m256 angle = _mm256_i32gather_ps(
      pixel_angle, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pixel_index + o)), 4);
  const __m256 on = _mm256_castsi256_ps(hit);
  const __m256 lod = LodAvx2(_mm256_and_ps(_mm256_load_ps(hits.range + o), on), angle,
                             _mm256_load_ps(hits.cosine + o), tpm, supersampling);
  _mm256_storeu_ps(lod_out, _mm256_and_ps(lod, on));
}
#endif

#if defined(__x86_64__) || defined(__i386__)
// ApplySensor's noiseless, linear-response case (gamma 1) for columns [0, w - w % 4): the same
// double operations in the same order, four pixels at a time. Returns the columns done.
__attribute__((target("avx2"))) int QuantiseLinearAvx2(const float* linear, const float* radius2,
                                                       int w, double vignetting, double gain,
                                                       double full_well, double max_value, int bits,
                                                       uint8_t* row) {
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d vig = _mm256_set1_pd(vignetting), g = _mm256_set1_pd(gain);
  const __m256d well = _mm256_set1_pd(full_well), top = _mm256_set1_pd(max_value);
  const __m256d half = _mm256_set1_pd(0.5);
  alignas(16) int32_t q[4];
  int c = 0;
  for (; c + 4 <= w; c += 4) {
    const __m256d l = _mm256_cvtps_pd(_mm_loadu_ps(linear + c));
    const __m256d r2 = _mm256_cvtps_pd(_mm_loadu_ps(radius2 + c));
    const __m256d e = _mm256_mul_pd(
        _mm256_mul_pd(_mm256_mul_pd(l, _mm256_sub_pd(one, _mm256_mul_pd(vig, r2))), g), well);
    const __m256d value = _mm256_min_pd(_mm256_max_pd(_mm256_div_pd(e, well), zero), one);
    const __m256d rounded = _mm256_round_pd(_mm256_add_pd(_mm256_mul_pd(value, top), half),
                                            _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    _mm_store_si128(reinterpret_cast<__m128i*>(q), _mm256_cvttpd_epi32(rounded));
    if (bits == 16) {
      uint16_t* row16 = reinterpret_cast<uint16_t*>(row);
      for (int i = 0; i < 4; ++i) row16[c + i] = static_cast<uint16_t>(q[i]);
    } else {
      for (int i = 0; i < 4; ++i) row[c + i] = static_cast<uint8_t>(q[i]);
    }
  }
  return c;
}
#endif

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
    BuildShadingTables();
    lanes_ = simd::ActiveIsa() >= simd::Isa::kAvx2;
    caster_ = params_.intersection == "auto" ? RectangleCaster::ForWorld(*setup.world) : nullptr;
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

  const LineOfSight* line_of_sight() const override { return scene_.get(); }

  RowTiming row_timing(int cam) const override {
    if (!cameras_[cam].renders) return {};
    return {params_.effects.line_delay_s, StampRow(cameras_[cam].rays->height())};
  }

  bool Render(int cam, TimeNs t_imu, RenderedImage* out) override {
    CameraState& state = cameras_[cam];
    VISIM_CHECK(state.renders) << "camera " << cam << " is not rendered";
    const CameraRays& rays = *state.rays;
    const CameraEffectsParams& fx = params_.effects;
    const int w = rays.width(), h = rays.height();
    const int subframes = fx.effective_subframes();
    const bool rolling = fx.line_delay_s > 0.0;
    const double stamp_row = StampRow(h);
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
    auto row_time = [&](double r, double offset_s) {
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
    const double period_s = 1e-9 * static_cast<double>(camera.frame_period_ns);
    if (geometry) {
      stamp_poses_.resize(pose_rows);
      next_poses_.resize(params_.flow ? pose_rows : 0);
      for (int r = 0; r < pose_rows; ++r) {
        if (!camera_pose(row_time(r, 0.0), &stamp_poses_[r])) return false;
        if (has_next) {
          has_next = camera_pose(row_time(r, period_s), &next_poses_[r]);
        }
      }
    }
    NextFrameRows next_rows;
    if (has_next && rolling) {
      next_rows.rows = next_poses_.data();
      next_rows.height = h;
      next_rows.exact = [&](double y, Pose* pose) {
        return camera_pose(row_time(y, period_s), pose);
      };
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
                      stamp_poses_[pose_row], has_next ? &next_poses_[pose_row] : nullptr,
                      next_rows.rows != nullptr ? &next_rows : nullptr, out);
        }
      }
    });
    return true;
  }

 private:
  // The row the stamp refers to in an image `height` rows tall (CameraEffectsParams::stamp_row).
  double StampRow(int height) const {
    return params_.effects.stamp_row == "first" ? 0.0 : 0.5 * (height - 1);
  }

  struct CameraState {
    bool renders = false;
    std::unique_ptr<CameraRays> rays;
    std::unique_ptr<CameraRays> centre_rays;  // for the geometry with supersampling; else `rays`
    RandomStream noise{0, ""};
  };

  explicit EmbreeRenderer(const Params& params) : params_(params) {}

  void BuildShadingTables() {
    const World& world = *setup_.world;
    tables_.assign(world.surfaces().size(), ShadingTable());
    for (size_t g = 0; g < world.surfaces().size(); ++g) {
      const Surface& surface = world.surfaces()[g];
      ShadingTable& table = tables_[g];
      for (size_t prim = 0; prim < surface.triangles.size(); ++prim) {
        const auto& st = surface.st[prim];
        table.s0.push_back(st[0].x());
        table.t0.push_back(st[0].y());
        table.s1.push_back(st[1].x());
        table.t1.push_back(st[1].y());
        table.s2.push_back(st[2].x());
        table.t2.push_back(st[2].y());
        const Eigen::Vector3f& normal = scene_->normal(g, prim);
        table.nx.push_back(normal.x());
        table.ny.push_back(normal.y());
        table.nz.push_back(normal.z());
        table.texels_per_metre.push_back(world.TexelsPerMetre(g, prim));
      }
    }
    surface_texels_per_metre_.clear();
    for (size_t g = 0; g < world.surfaces().size(); ++g) {
      surface_texels_per_metre_.push_back(
          world.surfaces()[g].triangles.empty() ? 0.0f : world.TexelsPerMetre(g, 0));
    }
  }

  // Adds the radiance of every sample of row `r`, seen from `pose`, to accum[pixel].
  void RenderRow(const CameraRays& rays, int r, const Pose& pose, float* accum) const {
    if (caster_ != nullptr) {
      RenderRowOfRectangles(rays, r, pose, accum);
      return;
    }
    const World& world = *setup_.world;
    const int spp = rays.samples_per_pixel();
    const float supersampling = static_cast<float>(params_.supersampling);
    const int samples = rays.samples_per_row();
    const float background = static_cast<float>(params_.background);
    const float* pixel_angle = rays.pixel_angle_row(r);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[kPacket];
    alignas(32) int pixel_index[kPacket];
    alignas(32) float lane_s[kPacket], lane_t[kPacket], lane_lod[kPacket], lane_value[kPacket];
    for (int k0 = 0; k0 < samples; k0 += kPacket) {
      const int count = FillPacket(rays, r, k0, pose, &packet, valid);
      rtcIntersect16(valid, scene_->scene(), &context, &packet);
      // The lanes that hit the packet's first hit surface are shaded together, where they can.
      unsigned lane_mask = 0;
      unsigned geom = RTC_INVALID_GEOMETRY_ID;
      for (int i = 0; i < count; ++i) {
        pixel_index[i] = (k0 + i) / spp;
        if (valid[i] == 0 || packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        if (geom == RTC_INVALID_GEOMETRY_ID) geom = packet.hit.geomID[i];
        if (packet.hit.geomID[i] == geom) lane_mask |= 1u << i;
      }
      for (int i = count; i < kPacket; ++i) pixel_index[i] = 0;
#if defined(__x86_64__) || defined(__i386__)
      const Texture* texture =
          lane_mask != 0 ? &world.textures()[world.surfaces()[geom].texture] : nullptr;
      if (lanes_ && texture != nullptr && texture->HasLaneSampling()) {
        for (int half = 0; half < 2; ++half) {
          if (((lane_mask >> (8 * half)) & 0xffu) == 0) continue;
          ShadeLanesAvx2(packet, half, lane_mask, tables_[geom], pixel_angle, pixel_index,
                         supersampling, lane_s + 8 * half, lane_t + 8 * half, lane_lod + 8 * half);
          texture->SampleAvx2(lane_s + 8 * half, lane_t + 8 * half, lane_lod + 8 * half,
                              lane_value + 8 * half);
        }
      } else {
        lane_mask = 0;
      }
#else
      lane_mask = 0;
#endif
      for (int i = 0; i < count; ++i) {
        const int pixel = pixel_index[i];
        if (valid[i] == 0) continue;  // no ray: black
        if (lane_mask & (1u << i)) {
          accum[pixel] += lane_value[i];
          continue;
        }
        const unsigned g = packet.hit.geomID[i];
        if (g == RTC_INVALID_GEOMETRY_ID) {
          accum[pixel] += background;
          continue;
        }
        const unsigned prim = packet.hit.primID[i];
        const ShadingTable& table = tables_[g];
        const ShadeInputs in = {packet.hit.u[i],
                                packet.hit.v[i],
                                table.s0[prim],
                                table.t0[prim],
                                table.s1[prim],
                                table.t1[prim],
                                table.s2[prim],
                                table.t2[prim],
                                table.nx[prim],
                                table.ny[prim],
                                table.nz[prim],
                                packet.ray.dir_x[i],
                                packet.ray.dir_y[i],
                                packet.ray.dir_z[i],
                                packet.ray.tfar[i],
                                pixel_angle[pixel],
                                table.texels_per_metre[prim]};
        float s, t, lod;
        ShadeScalar(in, supersampling, &s, &t, &lod);
        accum[pixel] += world.textures()[world.surfaces()[g].texture].Sample(s, t, lod);
      }
    }
  }

  // RenderRow for a world of rectangles: the analytic caster instead of Embree.
  void RenderRowOfRectangles(const CameraRays& rays, int r, const Pose& pose, float* accum) const {
    const World& world = *setup_.world;
    const int spp = rays.samples_per_pixel();
    const float supersampling = static_cast<float>(params_.supersampling);
    const int samples = rays.samples_per_row();
    const float background = static_cast<float>(params_.background);
    const float* pixel_angle = rays.pixel_angle_row(r);
    const float origin[3] = {pose.p_GC.x(), pose.p_GC.y(), pose.p_GC.z()};
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[kPacket];
    alignas(32) int pixel_index[kPacket];
    alignas(32) float lane_lod[kPacket], lane_value[kPacket], sampled[8];
    RectangleHits hits;
    for (int k0 = 0; k0 < samples; k0 += kPacket) {
      const int count = FillPacket(rays, r, k0, pose, &packet, valid);
      for (int i = 0; i < kPacket; ++i) pixel_index[i] = i < count ? (k0 + i) / spp : 0;
      caster_->Cast(origin, packet.ray.dir_x, packet.ray.dir_y, packet.ray.dir_z, valid, lanes_,
                    &hits);
#if defined(__x86_64__) || defined(__i386__)
      if (lanes_) {
        for (int o = 0; o < kPacket; o += 8) {
          RectangleLodLanesAvx2(hits, o, pixel_angle, pixel_index, supersampling,
                                surface_texels_per_metre_.data(), lane_lod + o);
          // One texture per pass over the eight lanes: usually one or two passes.
          unsigned todo = 0;
          for (int i = 0; i < 8; ++i) todo |= (hits.surface[o + i] >= 0 ? 1u : 0u) << i;
          while (todo != 0) {
            const int g = hits.surface[o + __builtin_ctz(todo)];
            const Texture& texture = world.textures()[world.surfaces()[g].texture];
            if (texture.HasLaneSampling()) {
              texture.SampleAvx2(hits.s + o, hits.t + o, lane_lod + o, sampled);
            }
            for (int i = 0; i < 8; ++i) {
              if (!(todo & (1u << i)) || hits.surface[o + i] != g) continue;
              lane_value[o + i] =
                  texture.HasLaneSampling()
                      ? sampled[i]
                      : texture.Sample(hits.s[o + i], hits.t[o + i], lane_lod[o + i]);
              todo &= ~(1u << i);
            }
          }
        }
      }
#endif
      for (int i = 0; i < count; ++i) {
        if (valid[i] == 0) continue;  // no ray: black
        const int g = hits.surface[i];
        if (g < 0) {
          accum[pixel_index[i]] += background;
          continue;
        }
        if (!lanes_) {
          const float lod = LodScalar(hits.range[i], pixel_angle[pixel_index[i]], hits.cosine[i],
                                      surface_texels_per_metre_[g], supersampling);
          lane_value[i] =
              world.textures()[world.surfaces()[g].texture].Sample(hits.s[i], hits.t[i], lod);
        }
        accum[pixel_index[i]] += lane_value[i];
      }
    }
  }

  // Depth and flow of row `r`'s pixel centres (`rays` has one sample per pixel) seen from
  // `stamp`; the flow to `next` (null: no next frame, the flow stays NaN), or with a rolling
  // shutter (`next_rows` not null) to where the next frame's rows see each point.
  void GeometryRow(const CameraRays& rays, const CameraModel& lens, int r, const Pose& stamp,
                   const Pose* next, const NextFrameRows* next_rows, RenderedImage* out) const {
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
    Pose landing;  // the next frame's pose at the row a point lands on
    // Per lane, where the last packet's point landed and how far from the one before: the flow is
    // smooth along a row, so that extrapolated is within a small fraction of a row of this
    // pixel's, and one projection mostly confirms it. Per lane, not from the pixel just before,
    // so that the lanes' projections do not wait for one another.
    double landing_row[kPacket], landing_step[kPacket];
    std::fill(landing_row, landing_row + kPacket, static_cast<double>(r));
    std::fill(landing_step, landing_step + kPacket, 0.0);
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
        const Pose* seen_from = next;
        if (next_rows == nullptr) {
          const Eigen::Vector3f to_point = p_G - next->p_GC;
          const Eigen::Vector3d p_C_next = (next->R_GC.transpose() * to_point).cast<double>();
          if (!lens.Project(p_C_next, &uv_next[i])) continue;
        } else {
          double row = landing_row[i] + landing_step[i];
          if (!ProjectAtLandingRow(lens, *next_rows, p_G, &row, &landing, &uv_next[i])) continue;
          landing_step[i] = row - landing_row[i];
          landing_row[i] = row;
          seen_from = &landing;
        }
        const Eigen::Vector3f to_point = p_G - seen_from->p_GC;
        // Hidden in the next frame when something lies between that camera and the point; the
        // ray stops just short of the point so that its own surface does not count.
        const float distance = to_point.norm();
        if (!(distance > 0.0f)) continue;
        visible[i] = -1;
        occlusion.org_x[i] = seen_from->p_GC.x();
        occlusion.org_y[i] = seen_from->p_GC.y();
        occlusion.org_z[i] = seen_from->p_GC.z();
        occlusion.dir_x[i] = to_point.x() / distance;
        occlusion.dir_y[i] = to_point.y() / distance;
        occlusion.dir_z[i] = to_point.z() / distance;
        occlusion.tnear[i] = 0.0f;
        occlusion.tfar[i] = distance * (1.0f - EmbreeScene::kOcclusionMargin);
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

  // Where the next frame's rows see p_G: the row y it lands on depends on the pose at y's time,
  // a fixed point found from the guess *row (each step shrinks the change by the line delay
  // times the image's speed in rows per second, about 1e-2), which it then holds. Converged to
  // a hundredth of a row: the time then is within a hundredth of a line delay, which moves a
  // point by about 1e-4 px. False where the lens cannot project it or the time is past the
  // trajectory.
  static bool ProjectAtLandingRow(const CameraModel& lens, const NextFrameRows& next_rows,
                                  const Eigen::Vector3f& p_G, double* row, Pose* landing,
                                  Eigen::Vector2d* uv) {
    constexpr int kMaxSteps = 8;
    constexpr double kConvergedRows = 1e-2;
    double y = *row;
    for (int step = 0; step < kMaxSteps; ++step) {
      if (!next_rows.At(y, landing)) return false;
      if (!lens.Project((landing->R_GC.transpose() * (p_G - landing->p_GC)).cast<double>(), uv)) {
        return false;
      }
      const bool converged = std::abs(uv->y() - y) < kConvergedRows;
      y = uv->y();
      if (converged) break;
    }
    *row = y;
    return true;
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
    int c = 0;
#if defined(__x86_64__) || defined(__i386__)
    if (lanes_ && !noise.has_value() && fx.gamma == 1.0) {
      c = QuantiseLinearAvx2(linear, rays.radius2_row(r), w, fx.vignetting, fx.gain, full_well,
                             max_value, fx.bits, row8);
    }
#endif
    for (; c < w; ++c) {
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
  std::vector<ShadingTable> tables_;         // per surface
  bool lanes_ = false;                       // shade with AVX2
  std::unique_ptr<RectangleCaster> caster_;  // the world's rectangles; null: Embree
  std::vector<float> surface_texels_per_metre_;
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::ImageRenderer, visim::EmbreeRenderer, "embree",
                      "ray casting with Intel Embree 3 through each camera's own lens model");
