// "euroc_images": the rendered images of an EuRoC/ASL folder, mav0/cam<i>/data/<t_cam ns>.png
// (the file names the euroc sink's mav0/cam<i>/data.csv lists), 8- or 16-bit grey PNGs written
// by OpenCV's imwrite. Images stream to disk: a writer thread encodes them while the engine
// renders the next ones, with at most `in_flight` frames queued (memory stays bounded).

#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "io/atomic_file.h"
#include "opencv2/imgcodecs.hpp"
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
      Field().Range(0, 9).Doc("OpenCV IMWRITE_PNG_COMPRESSION (0 none .. 9 smallest, slowest)"));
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
    Job job;
    job.path = absl::StrCat(dir_, "/cam", image.camera_id, "/data/", image.t_cam, ".png");
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [this] { return static_cast<int>(queue_.size()) < params_.in_flight; });
    // Reuse a written frame's buffer when one is free: no allocation per frame in steady state.
    if (!free_.empty()) {
      job.image = std::move(free_.back());
      free_.pop_back();
    }
    lock.unlock();
    const int type = image.bits == 16 ? CV_16UC1 : CV_8UC1;
    cv::Mat(image.height, image.width, type, const_cast<void*>(image.pixels), image.stride_bytes)
        .copyTo(job.image);
    lock.lock();
    queue_.push_back(std::move(job));
    lock.unlock();
    ready_.notify_one();
  }

  absl::Status Close(nlohmann::json* summary) override {
    StopWriter();
    VISIM_RETURN_IF_ERROR(folder_error_);
    if (!write_error_.empty()) return absl::InternalError(write_error_);
    nlohmann::json& me = (*summary)["euroc_images"];
    int64_t total = 0;
    for (const auto& [cam, count] : images_per_camera_) {
      me[absl::StrCat("cam", cam)] = count;
      total += count;
    }
    me["images"] = total;
    return absl::OkStatus();
  }

 private:
  struct Job {
    std::string path;
    cv::Mat image;
  };

  void WriteLoop() {
    const std::vector<int> options = {cv::IMWRITE_PNG_COMPRESSION, params_.png_compression};
    while (true) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping, and everything is written
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      const bool ok = cv::imwrite(job.path, job.image, options);
      std::lock_guard<std::mutex> lock(mutex_);
      if (!ok && write_error_.empty()) write_error_ = absl::StrCat("cannot write ", job.path);
      free_.push_back(std::move(job.image));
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
  absl::Status folder_error_;
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<Job> queue_;
  std::vector<cv::Mat> free_;
  std::string write_error_;
  bool stop_ = false;
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::OutputSink, visim::EurocImagesOutput, "euroc_images",
                      "rendered images as EuRoC mav0/cam<i>/data/<stamp>.png (OpenCV imwrite)");
