// "euroc_images": the rendered images of an EuRoC/ASL folder, mav0/cam<i>/data/<t_cam ns>.png
// (the file names the euroc sink's mav0/cam<i>/data.csv lists), 8- or 16-bit grey PNGs written
// with libpng (io/png_file: the bytes OpenCV's imwrite wrote). Images stream to disk: a writer
// thread encodes them while the engine renders the next ones, with at most `in_flight` frames
// queued (memory stays bounded).
//
// When the renderer gives ground-truth geometry (render.depth / render.flow), it goes beside:
//   mav0/cam<i>/depth/<t_cam ns>.png  16-bit grey, z depth in millimetres (TUM RGB-D's layout
//                                     with a factor of 1000), 0 = no surface, behind the camera
//                                     or beyond 65.535 m
//   mav0/cam<i>/flow/<t_cam ns>.png   the KITTI optical-flow PNG: 16-bit, channels R, G, B =
//                                     u * 64 + 2^15, v * 64 + 2^15, valid (1 or 0)

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "io/atomic_file.h"
#include "io/png_file.h"
#include "plugins/registry.h"
#include "sim/output_sink.h"

namespace visim {
namespace {

struct EurocImagesParams {
  int png_compression = 1;
  int in_flight = 3;
  template <typename V>
  void Fields(V& v) {
    v("png_compression", png_compression,
      Field().Range(0, 9).Doc("zlib level of the PNGs (0 none .. 9 smallest, slowest)"));
    v("in_flight", in_flight, Field().Range(1, 64).Doc("most frames queued for writing"));
  }
};

class EurocImagesOutput : public OutputSink {
 public:
  using Params = EurocImagesParams;
  static absl::StatusOr<std::unique_ptr<EurocImagesOutput>> Create(const Params& params) {
    return std::make_unique<EurocImagesOutput>(params);
  }
  explicit EurocImagesOutput(const Params& params) : params_(params) {}
  ~EurocImagesOutput() override { StopWriter(); }

  absl::Status Open(const OutputContext& context) override {
    dir_ = context.dir + "/mav0";
    writer_ = std::thread([this] { WriteLoop(); });
    return absl::OkStatus();
  }

  void OnImage(const CameraImage& image) override {
    if (!folder_error_.ok()) return;
    auto [it, added] = images_per_camera_.emplace(image.camera_id, 0);
    if (added) {
      folder_error_ = EnsureWritableDirectory(absl::StrCat(dir_, "/cam", image.camera_id, "/data"));
      if (!folder_error_.ok()) return;
    }
    ++it->second;
    if (added && image.depth_m != nullptr) {
      folder_error_ =
          EnsureWritableDirectory(absl::StrCat(dir_, "/cam", image.camera_id, "/depth"));
    }
    if (added && image.flow_px != nullptr && folder_error_.ok()) {
      folder_error_ = EnsureWritableDirectory(absl::StrCat(dir_, "/cam", image.camera_id, "/flow"));
    }
    if (!folder_error_.ok()) return;
    Job job;
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [this] { return static_cast<int>(queue_.size()) < params_.in_flight; });
    // Reuse a written frame's buffers (image, depth, flow) when one is free: no allocation per
    // frame in steady state.
    if (!free_.empty()) {
      job = std::move(free_.back());
      free_.pop_back();
    }
    lock.unlock();
    job.path = absl::StrCat(dir_, "/cam", image.camera_id, "/data/", image.t_cam, ".png");
    job.depth_path.clear();
    job.flow_path.clear();
    CopyImage(image, &job);
    if (image.depth_m != nullptr) {
      job.depth_path = absl::StrCat(dir_, "/cam", image.camera_id, "/depth/", image.t_cam, ".png");
      EncodeDepth(image, &job);
      ++depth_images_;
    }
    if (image.flow_px != nullptr) {
      job.flow_path = absl::StrCat(dir_, "/cam", image.camera_id, "/flow/", image.t_cam, ".png");
      EncodeFlow(image, &job);
      ++flow_images_;
    }
    lock.lock();
    queue_.push_back(std::move(job));
    lock.unlock();
    ready_.notify_one();
  }

  absl::Status Close(nlohmann::json* summary) override {
    StopWriter();
    VISIM_RETURN_IF_ERROR(folder_error_);
    VISIM_RETURN_IF_ERROR(write_error_);
    nlohmann::json& me = (*summary)["euroc_images"];
    int64_t total = 0;
    for (const auto& [cam, count] : images_per_camera_) {
      me[absl::StrCat("cam", cam)] = count;
      total += count;
    }
    me["images"] = total;
    if (depth_images_ > 0) me["depth_images"] = depth_images_;
    if (flow_images_ > 0) me["flow_images"] = flow_images_;
    return absl::OkStatus();
  }

 private:
  // One frame's files: the pixels (tightly packed rows) and where they go.
  struct Job {
    std::string path;
    PngPixels image;
    std::vector<uint8_t> image_pixels;
    std::string depth_path, flow_path;  // empty: none
    std::vector<uint16_t> depth, flow;  // grey; R, G, B
  };

  static void CopyImage(const CameraImage& image, Job* job) {
    const size_t row_bytes = static_cast<size_t>(image.width) * (image.bits == 16 ? 2 : 1);
    job->image_pixels.resize(row_bytes * image.height);
    for (int r = 0; r < image.height; ++r) {
      std::memcpy(job->image_pixels.data() + r * row_bytes,
                  static_cast<const uint8_t*>(image.pixels) + r * image.stride_bytes, row_bytes);
    }
    job->image = PngPixels{image.width, image.height, 1, image.bits, job->image_pixels.data()};
  }

  // Millimetres, rounded; 0 where there is no depth or it does not fit 16 bits.
  static void EncodeDepth(const CameraImage& image, Job* job) {
    job->depth.resize(static_cast<size_t>(image.width) * image.height);
    for (int r = 0; r < image.height; ++r) {
      const float* z = image.depth_m + static_cast<size_t>(r) * image.width;
      uint16_t* row = job->depth.data() + static_cast<size_t>(r) * image.width;
      for (int c = 0; c < image.width; ++c) {
        const double mm = std::round(static_cast<double>(z[c]) * 1000.0);
        row[c] = mm > 0.0 && mm <= 65535.0 ? static_cast<uint16_t>(mm) : 0;
      }
    }
  }

  // KITTI's flow PNG: R, G, B = u, v, valid.
  static void EncodeFlow(const CameraImage& image, Job* job) {
    job->flow.resize(3 * static_cast<size_t>(image.width) * image.height);
    auto encode = [](float f) {
      return static_cast<uint16_t>(std::clamp(std::round(f * 64.0 + 32768.0), 0.0, 65535.0));
    };
    for (int r = 0; r < image.height; ++r) {
      const float* f = image.flow_px + 2 * static_cast<size_t>(r) * image.width;
      uint16_t* row = job->flow.data() + 3 * static_cast<size_t>(r) * image.width;
      for (int c = 0; c < image.width; ++c) {
        const float u = f[2 * c], v = f[2 * c + 1];
        const bool valid = std::isfinite(u) && std::isfinite(v);
        row[3 * c] = valid ? encode(u) : 0;
        row[3 * c + 1] = valid ? encode(v) : 0;
        row[3 * c + 2] = valid ? 1 : 0;
      }
    }
  }

  absl::Status WriteJob(const Job& job, std::string* png) const {
    const int level = params_.png_compression;
    VISIM_RETURN_IF_ERROR(WritePngFile(job.path, job.image, level, png));
    if (!job.depth_path.empty()) {
      const PngPixels depth{job.image.width, job.image.height, 1, 16, job.depth.data()};
      VISIM_RETURN_IF_ERROR(WritePngFile(job.depth_path, depth, level, png));
    }
    if (!job.flow_path.empty()) {
      const PngPixels flow{job.image.width, job.image.height, 3, 16, job.flow.data()};
      VISIM_RETURN_IF_ERROR(WritePngFile(job.flow_path, flow, level, png));
    }
    return absl::OkStatus();
  }

  void WriteLoop() {
    std::string png;  // encoded bytes, reused frame after frame
    while (true) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping, and everything is written
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      absl::Status written;
      // Out of memory for the encoded bytes must fail the run with a message, not terminate
      // the process from this thread.
      try {
        written = WriteJob(job, &png);
      } catch (const std::exception& e) {
        written = absl::ResourceExhaustedError(absl::StrCat(job.path, ": ", e.what()));
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (!written.ok() && write_error_.ok()) write_error_ = written;
      free_.push_back(std::move(job));
      room_.notify_one();
    }
  }

  void StopWriter() {
    if (!writer_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    ready_.notify_one();
    writer_.join();
  }

  Params params_;
  std::string dir_;
  std::map<int, int64_t> images_per_camera_;
  int64_t depth_images_ = 0, flow_images_ = 0;
  absl::Status folder_error_;
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<Job> queue_;
  std::vector<Job> free_;     // written jobs whose buffers can be reused
  absl::Status write_error_;  // the first file that could not be written
  bool stop_ = false;
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::OutputSink, visim::EurocImagesOutput, "euroc_images",
                      "rendered images as EuRoC mav0/cam<i>/data/<stamp>.png (libpng)");
