#ifndef VISIM_RENDER_IMAGE_RENDERER_H_
#define VISIM_RENDER_IMAGE_RENDERER_H_

// The renderer category: camera images of a World seen through the rig's own lens models along
// the true trajectory. The engine builds one only when the scene has a "render" block, so a scene
// without images links no ray tracer at run time and pays nothing.

#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "camera/camera_model.h"
#include "features/line_of_sight.h"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"
#include "world/world.h"

namespace visim {

// One camera as the renderer sees it: a lens, where it sits on the IMU (T_IC), and the time from
// one of its frames to the next (the optical flow's target frame).
struct RenderCamera {
  std::string name;  // names its image-noise stream "<name>/image_noise"
  const CameraModel* lens = nullptr;
  Eigen::Matrix3d R_IC = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_IC = Eigen::Vector3d::Zero();
  TimeNs frame_period_ns = 0;
};

// Everything a renderer draws from; the pointers outlive the renderer.
struct RenderSetup {
  const World* world = nullptr;
  const Trajectory* trajectory = nullptr;
  std::vector<RenderCamera> cameras;
  uint64_t seed = 0;  // the scene's measurement seed
};

// One rendered frame. `linear` is the scene radiance per pixel before the camera effects that
// follow the optics (vignetting and the sensor: gain, noise, response, quantisation), averaged
// over the exposure's sub-frames; `pixels` is the output image, 8 or 16 bit.
//
// The ground-truth geometry, when the renderer is asked for it, is that of the ray through each
// pixel's centre (uv = (c, r)) at the pose of the row's stamp (no blur, no supersampling):
// `depth_m` the z coordinate in the camera frame of the surface it hits (0 where it hits none),
// and `flow_px` (u, v per pixel) the displacement to where that surface point projects in the
// camera's next frame (frame_period_ns later; with a rolling shutter, at the time of the row it
// lands on in that frame, where the next image shows it), NaN where the point is
// hidden there by other geometry or the lens cannot project it. Both are row-major, width
// values (pairs for flow) per row, and empty when not asked for.
struct RenderedImage {
  int width = 0, height = 0;
  int bits = 8;
  std::vector<float> linear;
  std::vector<uint8_t> pixels;  // row-major, width * bytes_per_pixel per row
  std::vector<float> depth_m;
  std::vector<float> flow_px;
  int bytes_per_pixel() const { return bits == 16 ? 2 : 1; }
  size_t stride_bytes() const { return static_cast<size_t>(width) * bytes_per_pixel(); }
};

class ImageRenderer {
 public:
  static constexpr char kCategory[] = "renderer";
  static constexpr char kCategoryDescription[] =
      "camera images rendered from the scene's world (ray casting, camera effects)";

  virtual ~ImageRenderer() = default;

  // Builds the acceleration structures and per-camera ray caches. InvalidArgument for a config
  // that does not fit the setup (e.g. a camera name that the rig lacks).
  virtual absl::Status Prepare(const RenderSetup& setup) = 0;

  // Whether camera `cam` (index into RenderSetup::cameras) is rendered at all.
  virtual bool Renders(int cam) const = 0;

  // Renders camera `cam`'s frame whose stamp row is exposed (its exposure centre) at IMU time
  // `t_imu`. False when a pose it needs lies outside the trajectory. Frames of one camera must
  // come in time order (the image-noise stream follows it). Not thread-safe: one caller.
  virtual bool Render(int cam, TimeNs t_imu, RenderedImage* out) = 0;
  // The occlusion test of the prepared world for the cameras' observations (so that the sparse
  // features are those the images show), or null; valid while the renderer lives.
  virtual const LineOfSight* line_of_sight() const { return nullptr; }
  // When a rendered camera's rows are exposed, after Prepare: row v (pixel centres at whole
  // numbers) at the frame's time plus (v - stamp_row) * line_delay_s; a line delay of 0 (the
  // default) is a global shutter.
  struct RowTiming {
    double line_delay_s = 0.0;
    double stamp_row = 0.0;
  };
  virtual RowTiming row_timing(int cam) const { return {}; }
};

}  // namespace visim

#endif  // VISIM_RENDER_IMAGE_RENDERER_H_
