#include "imu/imu.h"

#include <cmath>
#include <memory>
#include <vector>

#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "noise/seed_set.h"
#include "plugins/params.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

// A smooth analytic trajectory with closed-form derivatives: rotation about a fixed unit axis u
// by theta(t) = 0.6 sin(1.3 t) + 0.2 t (so w_I = theta' u exactly, in I and in G), and position
// p(t) = (2 sin(0.7 t), cos(1.1 t), 0.3 t^2).
class AnalyticTrajectory : public Trajectory {
 public:
  explicit AnalyticTrajectory(TimeRange range) : range_(range) {}
  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t_ns, Derivatives order, Kinematics* out) const override {
    if (!range_.Contains(t_ns)) return false;
    const double t = NanosToSeconds(t_ns);
    const Eigen::Vector3d u = Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0;
    const double theta = 0.6 * std::sin(1.3 * t) + 0.2 * t;
    out->R_GI = Eigen::AngleAxisd(theta, u).toRotationMatrix();
    out->p_GI = Eigen::Vector3d(2.0 * std::sin(0.7 * t), std::cos(1.1 * t), 0.3 * t * t);
    if (order == Derivatives::kPose) return true;
    out->w_I = (0.78 * std::cos(1.3 * t) + 0.2) * u;
    out->v_G = Eigen::Vector3d(1.4 * std::cos(0.7 * t), -1.1 * std::sin(1.1 * t), 0.6 * t);
    if (order == Derivatives::kVelocity) return true;
    out->alpha_I = (-1.014 * std::sin(1.3 * t)) * u;
    out->a_G = Eigen::Vector3d(-0.98 * std::sin(0.7 * t), -1.21 * std::cos(1.1 * t), 0.6);
    return true;
  }

 private:
  TimeRange range_;
};

constexpr TimeNs kSecond = kNanosPerSecond;

ImuParams NoiseFreeParams() {
  ImuParams params;
  params.gyro_noise.clear();
  params.accel_noise.clear();
  return params;
}

std::unique_ptr<Imu> MakeImu(const ImuParams& params, TimeNs first, uint64_t seed = 0) {
  auto imu = Imu::Create(params, RandomStream(seed, "imu0"), first);
  VISIM_CHECK(imu.ok()) << imu.status().message();
  return std::move(imu).value();
}

std::vector<ImuSample> GenerateAll(Imu* imu, const Trajectory& trajectory, size_t capacity,
                                   size_t batch) {
  std::vector<ImuSample> all(capacity);
  size_t total = 0;
  while (total < capacity) {
    const size_t want = std::min(batch, capacity - total);
    auto n = imu->Generate(trajectory, absl::MakeSpan(all.data() + total, want));
    VISIM_CHECK(n.ok()) << n.status().message();
    total += *n;
    if (*n < want) break;
  }
  all.resize(total);
  return all;
}

ImuParams ReadImuParams(const nlohmann::json& j) {
  auto params = ReadParams<ImuParams>(j);
  VISIM_CHECK(params.ok()) << params.status().message();
  return *params;
}

// Noise-free, identity intrinsics: the measurements are the analytic kinematics, bit for bit.
TEST(ImuTest, NoiseFreeEqualsAnalyticKinematicsExactly) {
  AnalyticTrajectory trajectory({0, 3 * kSecond});
  for (const ImuParams& params :
       {NoiseFreeParams(), ReadImuParams({{"gyro_noise", {{{"type", "openvins"}}}},
                                          {"accel_noise", {{{"type", "openvins"}}}}})}) {
    auto imu = MakeImu(params, 0);
    const std::vector<ImuSample> samples = GenerateAll(imu.get(), trajectory, 2000, 100);
    ASSERT_EQ(samples.size(), 1201u);  // 0 .. 3 s at 400 Hz, both ends included
    for (const ImuSample& s : samples) {
      Kinematics k;
      ASSERT_TRUE(trajectory.Evaluate(s.t, Derivatives::kAcceleration, &k));
      const Eigen::Vector3d f = k.R_GI.transpose() * (k.a_G + Eigen::Vector3d(0, 0, 9.81));
      ASSERT_EQ(s.wm, k.w_I) << s.t;
      ASSERT_EQ(s.am, f) << s.t;
      ASSERT_EQ(s.w_true, k.w_I);
      ASSERT_EQ(s.f_true, f);
      ASSERT_EQ(s.bias_gyro, Eigen::Vector3d::Zero());
      ASSERT_EQ(s.bias_accel, Eigen::Vector3d::Zero());
    }
  }
}

TEST(ImuTest, SpecificForceOfAStaticLevelImuIsPlusG) {
  AnalyticTrajectory unused({0, kSecond});
  ImuParams params = NoiseFreeParams();
  params.gravity = 9.80665;
  // f_I = R_GI^T [0 0 g]: for the analytic trajectory at t = 0 (R_GI = I, a_G = (0, -1.21, 0.6)).
  auto imu = MakeImu(params, 0);
  std::vector<ImuSample> s(1);
  ASSERT_EQ(*imu->Generate(unused, absl::MakeSpan(s)), 1u);
  EXPECT_EQ(s[0].f_true, Eigen::Vector3d(0.0, -1.21, 0.6 + 9.80665));
}

TEST(ImuTest, SampleTimesAreExactIntegerNanoseconds) {
  ImuParams params = NoiseFreeParams();
  auto imu400 = MakeImu(params, 1'000'000'007);
  EXPECT_EQ(imu400->SampleTime(0), 1'000'000'007);
  EXPECT_EQ(imu400->SampleTime(1), 1'002'500'007);
  EXPECT_EQ(imu400->SampleTime(400'000'000), 1'000'000'007 + 1'000'000 * kSecond);
  params.rate_hz = 300;  // 3333333.33 ns: rounded per sample, never accumulated
  auto imu300 = MakeImu(params, 0);
  EXPECT_EQ(imu300->SampleTime(1), 3'333'333);
  EXPECT_EQ(imu300->SampleTime(2), 6'666'667);
  EXPECT_EQ(imu300->SampleTime(3), 10'000'000);
  EXPECT_EQ(imu300->SampleTime(300'000'000'000), 1'000'000'000 * kSecond);
}

TEST(ImuTest, StopsAtTheEndOfTheTrajectoryAndCountsSamplesThrough) {
  AnalyticTrajectory trajectory({0, kSecond + 1'000'000});  // 1.001 s
  auto imu = MakeImu(NoiseFreeParams(), 0);
  EXPECT_EQ(imu->SamplesThrough(-1), 0);
  EXPECT_EQ(imu->SamplesThrough(0), 1);
  EXPECT_EQ(imu->SamplesThrough(2'499'999), 1);
  EXPECT_EQ(imu->SamplesThrough(2'500'000), 2);
  const std::vector<ImuSample> samples = GenerateAll(imu.get(), trajectory, 1000, 37);
  EXPECT_EQ(samples.size(), 401u);
  EXPECT_EQ(samples.back().t, kSecond);
  std::vector<ImuSample> more(5);
  EXPECT_EQ(*imu->Generate(trajectory, absl::MakeSpan(more)), 0u);
  EXPECT_EQ(imu->SamplesThrough(2 * kSecond), 400);  // samples 401 .. 800 are still to come
}

TEST(ImuTest, RejectsSamplesBeforeTheTrajectory) {
  AnalyticTrajectory trajectory({kSecond, 2 * kSecond});
  auto imu = MakeImu(NoiseFreeParams(), 0);
  std::vector<ImuSample> s(1);
  auto n = imu->Generate(trajectory, absl::MakeSpan(s));
  EXPECT_EQ(n.status().code(), absl::StatusCode::kOutOfRange);
}

// OpenVINS: omega_inGYRO = Tw R_IMUtoGYRO w_I + Tg f_I, accel_inACC = Ta R_IMUtoACC f_I.
TEST(ImuTest, IntrinsicsFollowOpenVinsModel) {
  AnalyticTrajectory trajectory({0, kSecond});
  ImuParams params = NoiseFreeParams();
  params.intrinsics.Tw << 1.01, 0, 0, 0.002, 0.99, 0, -0.003, 0.001, 1.02;  // lower: kalibr
  params.intrinsics.Ta << 0.98, 0, 0, 0.004, 1.03, 0, 0.001, -0.002, 1.005;
  params.intrinsics.R_IMUtoGYRO =
      Eigen::AngleAxisd(0.01, Eigen::Vector3d(0, 0.6, 0.8)).toRotationMatrix();
  params.intrinsics.R_IMUtoACC =
      Eigen::AngleAxisd(-0.02, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
  params.intrinsics.Tg << 1e-3, 2e-4, 0, 0, -1e-3, 3e-4, 5e-4, 0, 2e-3;
  auto imu = MakeImu(params, 0);
  const std::vector<ImuSample> samples = GenerateAll(imu.get(), trajectory, 100, 100);
  for (const ImuSample& s : samples) {
    const Eigen::Vector3d w = params.intrinsics.Tw * params.intrinsics.R_IMUtoGYRO * s.w_true +
                              params.intrinsics.Tg * s.f_true;
    const Eigen::Vector3d a = params.intrinsics.Ta * params.intrinsics.R_IMUtoACC * s.f_true;
    // The rotations are re-orthonormalised, which moves them by ~1e-16.
    ASSERT_LT((s.wm - w).norm(), 1e-14);
    ASSERT_LT((s.am - a).norm(), 1e-13);
    ASSERT_GT((s.wm - s.w_true).norm(), 1e-3);  // the intrinsics did something
  }
}

// The OpenVINS order of draws from the one measurement stream, replayed by hand:
// sample k: gyro white x3, accel white x3, then gyro bias step x3, accel bias step x3; the first
// sample has zero bias.
TEST(ImuTest, OpenVinsNoiseDrawsInOpenVinsOrder) {
  AnalyticTrajectory trajectory({0, kSecond});
  const ImuParams params;  // defaults: the OpenVINS noise values
  auto imu = MakeImu(params, 0, /*seed=*/5);
  const std::vector<ImuSample> samples = GenerateAll(imu.get(), trajectory, 10, 10);
  const double dt = 1.0 / 400.0;
  const double sw = 1.6968e-04 / std::sqrt(dt), sa = 2.0e-3 / std::sqrt(dt);
  const double swb = 1.9393e-05 * std::sqrt(dt), sab = 3.0e-3 * std::sqrt(dt);
  RandomStream replay(5, "imu0");
  Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  for (const ImuSample& s : samples) {
    Eigen::Vector3d wm, am;
    for (int i = 0; i < 3; ++i) wm[i] = (s.w_true[i] + bg[i]) + sw * replay.Normal();
    for (int i = 0; i < 3; ++i) am[i] = (s.f_true[i] + ba[i]) + sa * replay.Normal();
    ASSERT_EQ(s.wm, wm) << s.t;
    ASSERT_EQ(s.am, am) << s.t;
    ASSERT_EQ(s.bias_gyro, bg);
    ASSERT_EQ(s.bias_accel, ba);
    for (int i = 0; i < 3; ++i) bg[i] += swb * replay.Normal();
    for (int i = 0; i < 3; ++i) ba[i] += sab * replay.Normal();
  }
}

TEST(ImuTest, SameSeedGivesIdenticalSamplesWhateverTheBatchSize) {
  AnalyticTrajectory trajectory({0, 2 * kSecond});
  const ImuParams params;
  auto a = MakeImu(params, 0, 9), b = MakeImu(params, 0, 9);
  const std::vector<ImuSample> sa = GenerateAll(a.get(), trajectory, 801, 801);
  const std::vector<ImuSample> sb = GenerateAll(b.get(), trajectory, 801, 3);
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t i = 0; i < sa.size(); ++i) {
    ASSERT_EQ(sa[i].t, sb[i].t);
    ASSERT_EQ(sa[i].wm, sb[i].wm);
    ASSERT_EQ(sa[i].am, sb[i].am);
    ASSERT_EQ(sa[i].bias_accel, sb[i].bias_accel);
  }
  auto c = MakeImu(params, 0, 10);
  EXPECT_NE(GenerateAll(c.get(), trajectory, 1, 1)[0].wm, sa[0].wm);
}

// Each sensor has its own stream derived from (seed, name): using a camera's stream, before or
// between IMU batches, leaves the IMU samples unchanged.
TEST(ImuTest, ImuStreamDoesNotChangeWhenACameraIsAdded) {
  AnalyticTrajectory trajectory({0, kSecond});
  SeedSet seeds;
  seeds.measurements = 3;
  const ImuParams params;
  auto alone = Imu::Create(params, MakeStream(seeds, SeedKind::kMeasurements, "imu0"), 0);
  ASSERT_TRUE(alone.ok());
  const std::vector<ImuSample> reference = GenerateAll(alone->get(), trajectory, 400, 400);

  RandomStream camera = MakeStream(seeds, SeedKind::kMeasurements, "cam0");
  for (int i = 0; i < 1000; ++i) camera.Normal();
  auto with_camera = Imu::Create(params, MakeStream(seeds, SeedKind::kMeasurements, "imu0"), 0);
  ASSERT_TRUE(with_camera.ok());
  std::vector<ImuSample> interleaved(400);
  for (size_t k = 0; k < 400; k += 40) {
    ASSERT_EQ(*(*with_camera)->Generate(trajectory, absl::MakeSpan(&interleaved[k], 40)), 40u);
    for (int i = 0; i < 500; ++i) camera.Normal();  // a camera frame's pixel noise
  }
  for (size_t i = 0; i < reference.size(); ++i) {
    ASSERT_EQ(reference[i].wm, interleaved[i].wm);
    ASSERT_EQ(reference[i].am, interleaved[i].am);
  }
}

TEST(ImuParamsTest, ReadsTheSceneConfigBlockAndWritesItBack) {
  const nlohmann::json config = {
      {"rate_hz", 200},
      {"gravity", 9.80665},
      {"intrinsics",
       {{"model", "rpng"}, {"Tw", {{1.0, 0.01, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}}}},
      {"gyro_noise", {{{"type", "white"}, {"gyroscope_noise_density", 1e-4}}}},
      {"accel_noise",
       {{{"type", "openvins"}, {"accelerometer_noise_density", 2e-3}, {"random_walk", 1e-4}},
        {{"type", "saturation"}, {"range", 160.0}}}}};
  auto params = ReadParams<ImuParams>(config);
  ASSERT_TRUE(params.ok()) << params.status();
  EXPECT_EQ(params->rate_hz, 200.0);
  EXPECT_EQ(params->intrinsics.Tw(0, 1), 0.01);
  ASSERT_EQ(params->accel_noise.size(), 2u);
  EXPECT_EQ(params->accel_noise[1].type(), "saturation");
  // The resolved config reads back to the same thing.
  auto again = ReadParams<ImuParams>(WriteParams(*params));
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(WriteParams(*again), WriteParams(*params));
  // Defaults: 400 Hz, 9.81, OpenVINS noise values.
  auto defaults = ReadParams<ImuParams>(nlohmann::json::object());
  ASSERT_TRUE(defaults.ok()) << defaults.status();
  EXPECT_EQ(defaults->rate_hz, 400.0);
  EXPECT_EQ(defaults->gravity, 9.81);
  EXPECT_EQ(defaults->gyro_noise[0].config["noise_density"], 1.6968e-04);
}

TEST(ImuParamsTest, BadConfigsNameTheirJsonPath) {
  struct Case {
    nlohmann::json config;
    std::string expected;
  } cases[] = {
      {{{"rate_hz", 400.5}}, "rate_hz"},
      {{{"rate_hz", -1}}, "rate_hz"},
      {{{"gyro_noise", {{{"type", "openvins"}, {"noise_density", -1e-4}}}}},
       "gyro_noise[0].noise_density"},
      {{{"accel_noise", {{{"type", "white"}}, {{"type", "white"}, {"noise_density", "big"}}}}},
       "accel_noise[1].noise_density"},
      {{{"accel_noise", {{{"type", "white"}, {"gyroscope_noise_density", 1e-4}}}}},
       "accel_noise[0].gyroscope_noise_density"},
      {{{"gyro_noise",
         {{{"type", "openvins"}, {"noise_density", 1e-4}, {"gyroscope_noise_density", 1e-4}}}}},
       "gyro_noise[0]: the same parameter is given under several keys"},
      {{{"gyro_noise", {{{"type", "pink"}}}}}, "gyro_noise[0].type"},
      {{{"intrinsics", {{"Tw", {{1.0, 0.01, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}}}}},
       "intrinsics.Tw: must be lower triangular"},
      {{{"intrinsics",
         {{"model", "rpng"}, {"Ta", {{1.0, 0.0, 0.0}, {0.1, 1.0, 0.0}, {0.0, 0.0, 1.0}}}}}},
       "intrinsics.Ta: must be upper triangular"},
      {{{"intrinsics", {{"R_IMUtoACC", {{1.0, 0.1, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}}}}},
       "intrinsics.R_IMUtoACC: not a rotation"},
      {{{"intrinsics", {{"model", "pinhole"}}}}, "intrinsics.model"},
  };
  for (const Case& c : cases) {
    auto params = ReadParams<ImuParams>(c.config);
    ASSERT_FALSE(params.ok()) << c.config.dump();
    EXPECT_THAT(std::string(params.status().message()), HasSubstr(c.expected)) << c.config.dump();
  }
  // Non-finite values cannot come from a JSON file but can from code.
  auto inf = ReadParams<ImuParams>(
      {{"gyro_noise",
        {{{"type", "white"}, {"noise_density", std::numeric_limits<double>::infinity()}}}}});
  ASSERT_FALSE(inf.ok());
  EXPECT_THAT(std::string(inf.status().message()),
              HasSubstr("gyro_noise[0].noise_density: value must be finite"));
}

// The resolved config holds only the key a noise density was given under (it also wrote
// "noise_density": 0 beside it, which read as no noise); the resolved configs written that way
// still read, the 0 counting as not given.
TEST(ImuParamsTest, ResolvedNoiseHoldsOnlyTheKeyGiven) {
  const nlohmann::json config = {{"gyro_noise",
                                  {{{"type", "openvins"},
                                    {"gyroscope_noise_density", 1e-4},
                                    {"gyroscope_random_walk", 2e-5}}}}};
  auto params = ReadParams<ImuParams>(config);
  ASSERT_TRUE(params.ok()) << params.status();
  const nlohmann::json written = WriteParams(*params)["gyro_noise"][0];
  EXPECT_FALSE(written.contains("noise_density")) << written;
  EXPECT_FALSE(written.contains("random_walk")) << written;
  EXPECT_EQ(written["gyroscope_noise_density"], 1e-4);
  nlohmann::json earlier = config;
  earlier["gyro_noise"][0]["noise_density"] = 0.0;
  earlier["gyro_noise"][0]["random_walk"] = 0.0;
  EXPECT_TRUE(ReadParams<ImuParams>(earlier).ok());
}

}  // namespace
}  // namespace visim
