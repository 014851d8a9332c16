// "tum_groundtruth": the true trajectory as a TUM file (`t x y z qx qy qz qw`, t in seconds) at
// a chosen rate over the simulated span, written with round-trip-exact numbers.

#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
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
    return absl::OkStatus();
  }

  // Nothing per event (see Close). Written block by block on an output thread as the IMU passed
  // instead, the file cost 2 % more of a run's CPU, for a few ms of wall time.
  std::vector<EventSink*> Parts() override { return {}; }

  // Independent of the measurement events: sampled from the trajectory at the end.
  absl::Status Close(nlohmann::json* summary) override {
    TextWriter out;
    VISIM_RETURN_IF_ERROR(out.Open(context_.dir + "/" + params_.file));
    out.Append("# t x y z qx qy qz qw  (visim ground truth, pose of the IMU in G)");
    out.EndLine();
    const SampleClock clock(context_.simulated.begin, params_.rate_hz);
    // The poses a block of times at a time: the trajectory's sorted evaluation shares the segment
    // work between neighbouring times (and gives each time Evaluate()'s bits).
    constexpr int64_t kBlock = 256;
    std::vector<TimeNs> times;
    std::vector<Kinematics> poses(kBlock);
    int64_t rows = 0;
    for (bool more = true; more;) {
      times.clear();
      for (int64_t i = rows; i < rows + kBlock; ++i) {
        const TimeNs t = clock.At(i);
        if (t > context_.simulated.end) break;
        times.push_back(t);
      }
      more = static_cast<int64_t>(times.size()) == kBlock;
      size_t valid = times.size();
      if (!context_.trajectory->EvaluateSorted(times, Derivatives::kPose, poses.data())) {
        // A time past the trajectory's valid range ends the file there, as one at a time.
        valid = 0;
        while (valid < times.size() &&
               context_.trajectory->Evaluate(times[valid], Derivatives::kPose, &poses[valid])) {
          ++valid;
        }
        more = false;
      }
      for (size_t j = 0; j < valid; ++j) WriteRow(times[j], poses[j], &out);
      rows += static_cast<int64_t>(valid);
    }
    VISIM_RETURN_IF_ERROR(out.Close());
    (*summary)["tum_groundtruth"] = {{"file", params_.file}, {"rows", rows}};
    return absl::OkStatus();
  }

 private:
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
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(
    visim::OutputSink, visim::TumGroundTruthOutput, "tum_groundtruth",
    "TUM pose file (t x y z qx qy qz qw) of the true trajectory at a chosen rate");
