// "tum_groundtruth": the true trajectory as a TUM file (`t x y z qx qy qz qw`, t in seconds) at
// a chosen rate over the simulated span, written with round-trip-exact numbers.

#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "imu/imu.h"
#include "io/text_writer.h"
#include "plugins/registry.h"
#include "sim/output_sink.h"
#include "trajectory/decimal_time.h"
#include "trajectory/sample_clock.h"

namespace visim {
namespace {

struct TumGroundTruthParams {
  double rate_hz = 100.0;
  std::string file = "groundtruth_tum.txt";
  template <typename V>
  void Fields(V& v) {
    v("rate_hz", rate_hz, Field().Positive().Max(1e6).Doc("poses per second"));
    v("file", file, Field().Doc("file name inside the output folder"));
  }
};

class TumGroundTruthOutput : public OutputSink {
 public:
  using Params = TumGroundTruthParams;
  static absl::StatusOr<std::unique_ptr<TumGroundTruthOutput>> Create(const Params& params) {
    if (params.file.empty() || params.file.find('/') != std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("tum_groundtruth.file: \"", params.file, "\" must be a plain file name"));
    }
    return std::make_unique<TumGroundTruthOutput>(params);
  }
  explicit TumGroundTruthOutput(const Params& params) : params_(params) {}

  absl::Status Open(const OutputContext& context) override {
    context_ = context;
    VISIM_RETURN_IF_ERROR(out_.Open(context_.dir + "/" + params_.file));
    out_.Append("# t x y z qx qy qz qw  (visim ground truth, pose of the IMU in G)");
    out_.EndLine();
    clock_ = SampleClock(context_.simulated.begin, params_.rate_hz);
    next_block_end_ = clock_.At(kBlock - 1);
    return absl::OkStatus();
  }

  // The rows do not depend on the events, but a block of them is written once the IMU has passed
  // its last time: so the file is written on an output thread, alongside the others, instead of
  // on the main thread after them.
  void OnImu(const ImuSample& s) override {
    while (more_ && next_block_end_ <= s.t) WriteBlock();
  }

  absl::Status Close(nlohmann::json* summary) override {
    while (more_) WriteBlock();
    VISIM_RETURN_IF_ERROR(out_.Close());
    (*summary)["tum_groundtruth"] = {{"file", params_.file}, {"rows", rows_}};
    return absl::OkStatus();
  }

 private:
  // The poses a block of times at a time: the trajectory's sorted evaluation shares the segment
  // work between neighbouring times (and gives each time Evaluate()'s bits).
  static constexpr int64_t kBlock = 256;

  // The next block of rows (fewer at the end of the simulated span, or where the trajectory
  // ends).
  void WriteBlock() {
    times_.clear();
    for (int64_t i = rows_; i < rows_ + kBlock; ++i) {
      const TimeNs t = clock_.At(i);
      if (t > context_.simulated.end) break;
      times_.push_back(t);
    }
    more_ = static_cast<int64_t>(times_.size()) == kBlock;
    size_t valid = times_.size();
    if (!context_.trajectory->EvaluateSorted(times_, Derivatives::kPose, poses_.data())) {
      // A time past the trajectory's valid range ends the file there, as one at a time.
      valid = 0;
      while (valid < times_.size() &&
             context_.trajectory->Evaluate(times_[valid], Derivatives::kPose, &poses_[valid])) {
        ++valid;
      }
      more_ = false;
    }
    for (size_t j = 0; j < valid; ++j) WriteRow(times_[j], poses_[j], &out_);
    rows_ += static_cast<int64_t>(valid);
    next_block_end_ = clock_.At(rows_ + kBlock - 1);
  }

  static void WriteRow(TimeNs t, const Kinematics& k, TextWriter* out) {
    Eigen::Quaterniond q(k.R_GI);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    char stamp[kMaxDecimalSecondsChars];
    out->Append(absl::string_view(stamp, FormatDecimalSeconds(t, stamp)));
    const double values[7] = {k.p_GI.x(), k.p_GI.y(), k.p_GI.z(), q.x(), q.y(), q.z(), q.w()};
    out->Char(' ');
    out->AppendDoubles(values, 7, ' ');
    out->EndLine();
  }

  Params params_;
  OutputContext context_;
  TextWriter out_;
  SampleClock clock_{0, 1.0};  // the rows' clock, set by Open
  std::vector<TimeNs> times_;
  std::vector<Kinematics> poses_ = std::vector<Kinematics>(kBlock);
  int64_t rows_ = 0;
  bool more_ = true;
  TimeNs next_block_end_ = 0;  // the next block's last time (a division to compute: kept)
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(
    visim::OutputSink, visim::TumGroundTruthOutput, "tum_groundtruth",
    "TUM pose file (t x y z qx qy qz qw) of the true trajectory at a chosen rate");
