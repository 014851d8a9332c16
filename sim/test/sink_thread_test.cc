// The output thread hands the sinks the same calls, in the same order and with the same data, as
// calling them directly; the caller may reuse its buffers as soon as a call returns.

#include "sim/sink_thread.h"

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

// Writes every call it sees as one line of text, data included.
class RecordingSink : public OutputSink {
 public:
  absl::Status Open(const OutputContext&) override { return absl::OkStatus(); }
  void OnImu(const ImuSample& s) override {
    lines.push_back(absl::StrCat("imu ", s.t, " ", s.wm.x(), " ", s.am.z(), " ", s.p_GI.y()));
  }
  void OnFrame(const CameraFrame& f) override {
    std::string line = absl::StrCat("frame ", f.camera_id, " ", f.t_cam, " ", f.t_imu);
    for (const CameraObservation& o : *f.observations) {
      absl::StrAppend(&line, " ", o.feature_id, ":", o.uv_noisy.x());
    }
    lines.push_back(line);
  }
  void OnImage(const CameraImage& image) override {
    std::string line = absl::StrCat("image ", image.camera_id, " ", image.t_cam, " ", image.width,
                                    "x", image.height, " ", image.bits);
    const size_t row_bytes = static_cast<size_t>(image.width) * (image.bits == 16 ? 2 : 1);
    for (int r = 0; r < image.height; ++r) {
      const auto* row = static_cast<const uint8_t*>(image.pixels) + r * image.stride_bytes;
      for (size_t c = 0; c < row_bytes; ++c) absl::StrAppend(&line, " ", row[c]);
    }
    const int n = image.width * image.height;
    if (image.depth_m != nullptr) {
      for (int i = 0; i < n; ++i) absl::StrAppend(&line, " d", image.depth_m[i]);
    }
    if (image.flow_px != nullptr) {
      for (int i = 0; i < 2 * n; ++i) absl::StrAppend(&line, " f", image.flow_px[i]);
    }
    lines.push_back(line);
  }
  absl::Status Close(nlohmann::json*) override { return absl::OkStatus(); }

  std::vector<std::string> lines;
};

// A run's events, delivered through `deliver` with the caller's buffers overwritten right after
// each call (as the engine reuses them).
template <typename Deliver>
void Drive(Deliver& deliver) {
  ImuSample s;
  std::vector<CameraObservation> observations;
  std::vector<uint8_t> pixels;  // 3 x 2 image, 8 bit, rows 5 bytes apart
  std::vector<float> depth, flow;
  for (int k = 0; k < 20000; ++k) {
    s.t = 1000 + 2500 * k;
    s.wm.x() = 0.001 * k;
    s.am.z() = 9.81 + k;
    s.p_GI.y() = -0.5 * k;
    deliver.OnImu(s);
    s = ImuSample();  // the caller's buffer, reused
    if (k % 40 == 0) {
      observations.assign(k % 7, CameraObservation());
      for (size_t i = 0; i < observations.size(); ++i) {
        observations[i].feature_id = k + i;
        observations[i].uv_noisy.x() = 0.25 * i;
      }
      const CameraFrame frame{k % 3, 10 * k, 10 * k + 1, &observations};
      deliver.OnFrame(frame);
      observations.assign(3, CameraObservation());  // reused
      if (k % 80 == 0) {
        pixels.assign(5 * 2, 0);
        for (int i = 0; i < 10; ++i) pixels[i] = static_cast<uint8_t>(k + i);
        depth.assign(6, 1.5f + k);
        flow.assign(12, -0.5f * k);
        CameraImage image;
        image.camera_id = frame.camera_id;
        image.t_cam = frame.t_cam;
        image.width = 3;
        image.height = 2;
        image.pixels = pixels.data();
        image.stride_bytes = 5;
        image.depth_m = k % 160 == 0 ? depth.data() : nullptr;
        image.flow_px = flow.data();
        deliver.OnImage(image);
        pixels.assign(10, 255);  // reused
        depth.assign(6, 0.0f);
        flow.assign(12, 0.0f);
      }
    }
  }
}

struct Direct {
  std::vector<EventSink*> sinks;
  void OnImu(const ImuSample& s) {
    for (EventSink* sink : sinks) sink->OnImu(s);
  }
  void OnFrame(const CameraFrame& f) {
    for (EventSink* sink : sinks) sink->OnFrame(f);
  }
  void OnImage(const CameraImage& i) {
    for (EventSink* sink : sinks) sink->OnImage(i);
  }
};

// With one worker or several (fewer than, as many as and more than the parts), every part sees
// the calls it would see directly.
TEST(SinkThread, SinksSeeTheSameCallsAsDirectly) {
  constexpr int kParts = 3;
  RecordingSink direct[kParts];
  Direct calls{{&direct[0], &direct[1], &direct[2]}};
  Drive(calls);
  ASSERT_EQ(direct[0].lines.size(), 20000u + 500u + 250u);
  for (const int workers : {1, 2, 3, 5}) {
    RecordingSink threaded[kParts];
    {
      SinkThread thread({&threaded[0], &threaded[1], &threaded[2]}, workers);
      Drive(thread);
      thread.Finish();
      EXPECT_GE(thread.worker_cpu_s(), thread.busiest_worker_cpu_s());
      EXPECT_GE(thread.busiest_worker_cpu_s(), 0.0);
    }
    for (int i = 0; i < kParts; ++i) {
      EXPECT_EQ(threaded[i].lines, direct[i].lines) << workers << " workers, part " << i;
    }
  }
}

// A slow part holds back the batches it has not replayed; the others run ahead of it only as far
// as the queue allows, and nothing is lost or reordered.
TEST(SinkThread, ASlowPartHoldsTheQueueWithoutLosingEvents) {
  class SlowSink : public RecordingSink {
   public:
    void OnImu(const ImuSample& s) override {
      if (s.t % 64 == 0) std::this_thread::sleep_for(std::chrono::microseconds(50));
      RecordingSink::OnImu(s);
    }
  };
  RecordingSink direct_fast, threaded_fast;
  SlowSink direct_slow, threaded_slow;
  Direct calls{{&direct_fast, &direct_slow}};
  Drive(calls);
  {
    SinkThread thread({&threaded_fast, &threaded_slow}, 2);
    Drive(thread);
  }
  EXPECT_EQ(threaded_fast.lines, direct_fast.lines);
  EXPECT_EQ(threaded_slow.lines, direct_slow.lines);
}

// A part's exception on a worker reaches the caller (the run unwinds and removes its folder)
// instead of ending the process; the other parts get no more events, and the destructor, which
// may run while that exception unwinds, throws nothing.
TEST(SinkThread, APartsExceptionIsRethrownOnTheCallersThread) {
  class ThrowingSink : public RecordingSink {
   public:
    void OnImu(const ImuSample& s) override {
      if (s.t == 3000) throw std::runtime_error("buffer overrun");
      RecordingSink::OnImu(s);
    }
  };
  for (const int workers : {1, 2}) {
    RecordingSink fine;
    ThrowingSink throwing;
    std::string caught;
    try {
      SinkThread thread({&fine, &throwing}, workers);
      for (int i = 0; i < 100000; ++i) {
        ImuSample s;
        s.t = i;
        thread.OnImu(s);
      }
      thread.Finish();
    } catch (const std::runtime_error& e) {
      caught = e.what();
    }
    EXPECT_EQ(caught, "buffer overrun") << workers << " workers";
    EXPECT_EQ(throwing.lines.size(), 3000u);
    EXPECT_LT(fine.lines.size(), 100000u);
  }
  // Finish() rethrows what the last batch threw; the destructor alone does not.
  ThrowingSink throwing;
  ImuSample s;
  s.t = 3000;
  {
    SinkThread thread({&throwing}, 1);
    thread.OnImu(s);
    EXPECT_THROW(thread.Finish(), std::runtime_error);
  }
  {
    SinkThread thread({&throwing}, 1);
    thread.OnImu(s);
  }
}

TEST(SinkThread, FinishesOnDestructionAndWithNoEventsOrNoParts) {
  RecordingSink sink;
  { SinkThread thread({&sink}, 1); }
  EXPECT_TRUE(sink.lines.empty());
  {
    SinkThread thread({&sink}, 2);
    ImuSample s;
    s.t = 7;
    thread.OnImu(s);
  }  // not finished explicitly: the destructor delivers the rest
  ASSERT_EQ(sink.lines.size(), 1u);
  EXPECT_EQ(sink.lines[0].rfind("imu 7 ", 0), 0u);
  {
    SinkThread thread({}, 2);
    Drive(thread);
  }
}

}  // namespace
}  // namespace visim
