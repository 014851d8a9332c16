#include "render/embree_scene.h"

#include <algorithm>
#include <string>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace visim {

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

absl::StatusOr<std::unique_ptr<EmbreeScene>> EmbreeScene::Create(const World& world, int threads) {
  std::unique_ptr<EmbreeScene> out(new EmbreeScene());
  const std::string config = absl::StrCat("threads=", threads);
  out->device_ = rtcNewDevice(config.c_str());
  if (out->device_ == nullptr) return absl::InternalError("rtcNewDevice failed");
  out->scene_ = rtcNewScene(out->device_);
  rtcSetSceneBuildQuality(out->scene_, RTC_BUILD_QUALITY_HIGH);
  for (size_t s = 0; s < world.surfaces().size(); ++s) {
    const Surface& surface = world.surfaces()[s];
    RTCGeometry geometry = rtcNewGeometry(out->device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), surface.vertices.size()));
    for (size_t v = 0; v < surface.vertices.size(); ++v) {
      for (int i = 0; i < 3; ++i) vertices[3 * v + i] = surface.vertices[v][i];
    }
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), surface.triangles.size()));
    std::vector<Eigen::Vector3f> normals(surface.triangles.size());
    for (size_t t = 0; t < surface.triangles.size(); ++t) {
      const auto& tri = surface.triangles[t];
      for (int i = 0; i < 3; ++i) indices[3 * t + i] = tri[i];
      const Eigen::Vector3f& a = surface.vertices[tri[0]];
      normals[t] = (surface.vertices[tri[1]] - a).cross(surface.vertices[tri[2]] - a).normalized();
    }
    out->normals_.push_back(std::move(normals));
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(out->scene_, geometry, static_cast<unsigned>(s));
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(out->scene_);
  if (rtcGetDeviceError(out->device_) != RTC_ERROR_NONE) {
    return absl::InternalError("Embree failed to build the world's scene");
  }
  return out;
}

void EmbreeScene::Test(absl::Span<const Eigen::Vector3d> from,
                       absl::Span<const Eigen::Vector3d> points,
                       std::vector<uint8_t>* clear) const {
  VISIM_CHECK(from.size() == 1 || from.size() == points.size())
      << from.size() << " ray origins for " << points.size() << " points";
  clear->assign(points.size(), 0);
  const bool one_origin = from.size() == 1;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) RTCRay16 rays;
  alignas(64) int valid[16];
  for (size_t begin = 0; begin < points.size(); begin += 16) {
    const size_t count = std::min<size_t>(16, points.size() - begin);
    for (size_t i = 0; i < 16; ++i) {
      valid[i] = 0;
      if (i >= count) continue;
      const Eigen::Vector3d& origin = from[one_origin ? 0 : begin + i];
      const Eigen::Vector3f to = (points[begin + i] - origin).cast<float>();
      const float distance = to.norm();
      if (!(distance > 0.0f)) {
        (*clear)[begin + i] = 1;  // at the camera centre: nothing in between
        continue;
      }
      valid[i] = -1;
      rays.org_x[i] = static_cast<float>(origin.x());
      rays.org_y[i] = static_cast<float>(origin.y());
      rays.org_z[i] = static_cast<float>(origin.z());
      rays.dir_x[i] = to.x() / distance;
      rays.dir_y[i] = to.y() / distance;
      rays.dir_z[i] = to.z() / distance;
      rays.tnear[i] = 0.0f;
      rays.tfar[i] = distance * (1.0f - kOcclusionMargin);
      rays.time[i] = 0.0f;
      rays.mask[i] = 0xffffffffu;
      rays.id[i] = 0;
      rays.flags[i] = 0;
    }
    rtcOccluded16(valid, scene_, &context, &rays);
    // rtcOccluded16 sets tfar to -inf where the ray hits something.
    for (size_t i = 0; i < count; ++i) {
      if (valid[i] != 0) (*clear)[begin + i] = rays.tfar[i] >= 0.0f ? 1 : 0;
    }
  }
}

}  // namespace visim
