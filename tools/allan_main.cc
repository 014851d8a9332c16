// Overlapping Allan deviation of a simulated static IMU or of an IMU log, with the fitted noise
// terms, a CSV of the curves and a log-log plot.
//
//   bazel run //tools:allan -- --rate_hz=200 --duration_s=7200 --seed=3
//   bazel run //tools:allan -- --imu_config=scene.json --duration_s=3600
//   bazel run //tools:allan -- --input_csv=mav0/imu0/data.csv
//
// Writes allan.csv (tau and the Allan deviation of the six channels), allan_fit.csv (the fitted
// white-noise density N at tau = 1 s, random walk K at tau = 3 s and the bias instability B
// derived from the flat minimum of each channel, plus the configured N, K and B of a simulated
// IMU, B being the sigma of its Gauss-Markov bias, 0 for none) and allan.png.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/json_file.h"
#include "base/status_macros.h"
#include "imu/imu.h"
#include "imu/imu_csv.h"
#include "imu/imu_static_trajectory.h"
#include "io/progress.h"
#include "io/text_writer.h"
#include "noise/allan.h"
#include "noise/chain_densities.h"
#include "noise/random_stream.h"
#include "noise/units.h"
#include "plugins/params.h"
#include "tools/cli.h"
#include "tools/progress_flags.h"

ABSL_FLAG(std::string, input_csv, "",
          "IMU log in the EuRoC imu0/data.csv layout; if empty, a static IMU is simulated");
ABSL_FLAG(std::string, imu_config, "",
          "JSON file with the IMU params (an object, or a scene with an \"imu\" block): what "
          "is simulated, overriding the noise flags below; with --input_csv, the log's IMU, "
          "whose configured noise the table and the fit CSV then show");
ABSL_FLAG(double, rate_hz, 400.0, "simulated IMU rate [Hz]");
ABSL_FLAG(double, duration_s, 3600.0, "simulated duration [s]");
ABSL_FLAG(double, gyro_noise_density, 1.6968e-4, "gyro white noise [rad/s/sqrt(Hz)]");
ABSL_FLAG(double, gyro_random_walk, 1.9393e-5, "gyro bias random walk [rad/s^2/sqrt(Hz)]");
ABSL_FLAG(double, accel_noise_density, 2.0e-3, "accel white noise [m/s^2/sqrt(Hz)]");
ABSL_FLAG(double, accel_random_walk, 3.0e-3, "accel bias random walk [m/s^3/sqrt(Hz)]");
ABSL_FLAG(uint64_t, seed, 0, "measurement seed of the simulated IMU (stream \"imu0\")");
ABSL_FLAG(double, max_memory_gb, 4.0,
          "refuse a simulation whose samples would take more memory than this [GB]");
ABSL_FLAG(int, points_per_decade, 10, "cluster times per decade");
ABSL_FLAG(std::string, out_csv, "allan.csv", "Allan deviation curves (fits go to *_fit.csv)");
ABSL_FLAG(std::string, plot, "allan.png", "log-log plot; empty for none");
ABSL_FLAG(std::string, plot_script, "", "allan_plot.py; default: the one shipped with the tool");
ABSL_FLAG(std::string, python, "", "python interpreter with matplotlib (default: python3)");

namespace {

using visim::cli::kExitBadInput;
using visim::cli::kExitOk;

constexpr char kTool[] = "allan";
constexpr char kUsage[] =
    "Overlapping Allan deviation of a simulated static IMU or of an IMU CSV log.\n"
    "usage: bazel run //tools:allan -- [--input_csv=imu.csv | --imu_config=imu.json | "
    "--rate_hz=.. --duration_s=.. --gyro_noise_density=.. ...] [--out_csv=allan.csv] "
    "[--plot=allan.png]";
constexpr const char* kChannels[6] = {"gyro_x",  "gyro_y",  "gyro_z",
                                      "accel_x", "accel_y", "accel_z"};

struct Signal {
  std::vector<std::vector<double>> channels;  // 6 x n
  double dt = 0.0;
  std::string source;
  // The white-noise density and random walk the IMU was configured with, per channel, when
  // the signal was simulated (unknown for a log).
  bool configured_known = false;
  double configured_white[6] = {};
  double configured_walk[6] = {};
  double configured_bias_instability[6] = {};  // 0: the chain has no bias-instability process
};

// The bias instability an IMU noise chain was configured with: the steady-state sigma of its
// Gauss-Markov biases (root sum of squares if several); 0 when it has none.
double ConfiguredBiasInstability(const nlohmann::json& chain) {
  double variance = 0.0;
  for (const nlohmann::json& process : chain) {
    if (process.value("type", std::string()) != "gauss_markov") continue;
    const auto datasheet = process.find("bias_instability_deg_per_h");
    const double sigma = datasheet != process.end() && datasheet->is_number()
                             ? datasheet->get<double>() * visim::kDegPerHourToRadPerSecond
                             : process.value("sigma", 0.0);
    variance += sigma * sigma;
  }
  return std::sqrt(variance);
}

absl::StatusOr<Signal> FromCsv(const std::string& path) {
  VISIM_ASSIGN_OR_RETURN(visim::ImuLog log, visim::ReadEurocImuCsv(path));
  if (log.t.size() < 10) return absl::InvalidArgumentError(path + ": fewer than 10 samples");
  std::vector<visim::TimeNs> steps(log.t.size() - 1);
  for (size_t i = 1; i < log.t.size(); ++i) steps[i - 1] = log.t[i] - log.t[i - 1];
  std::vector<visim::TimeNs> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  Signal s;
  s.dt = visim::NanosToSeconds(sorted[sorted.size() / 2]);
  // The Allan deviation assumes uniform sampling; report gaps rather than hide them.
  const int64_t gaps = std::count_if(steps.begin(), steps.end(), [&](visim::TimeNs d) {
    return visim::NanosToSeconds(d) > 1.5 * s.dt;
  });
  if (gaps > 0) {
    std::fprintf(stderr, "%s: warning: %lld gaps longer than 1.5 sample intervals in %s\n", kTool,
                 static_cast<long long>(gaps), path.c_str());
  }
  s.channels.assign(6, std::vector<double>(log.t.size()));
  for (size_t i = 0; i < log.t.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      s.channels[a][i] = log.w[i][a];
      s.channels[3 + a][i] = log.a[i][a];
    }
  }
  s.source = absl::StrCat(path, " (", log.t.size(), " samples, median dt ", s.dt, " s)");
  return s;
}

// The noise the signal's IMU was configured with, for the table's "configured" columns (the
// densities are continuous-time, so a log at another rate compares as well).
void SetConfigured(const visim::ImuParams& params, Signal* s) {
  const nlohmann::json json = visim::WriteParams(params);
  const visim::NoiseDensities chains[2] = {visim::ChainDensities(json["gyro_noise"]),
                                           visim::ChainDensities(json["accel_noise"])};
  s->configured_known = true;
  for (int c = 0; c < 6; ++c) {
    s->configured_white[c] = chains[c / 3].noise_density;
    s->configured_walk[c] = chains[c / 3].random_walk;
    s->configured_bias_instability[c] =
        ConfiguredBiasInstability(json[c < 3 ? "gyro_noise" : "accel_noise"]);
  }
}

absl::StatusOr<visim::ImuParams> SimulationParams() {
  const std::string config_path = absl::GetFlag(FLAGS_imu_config);
  if (!config_path.empty()) {
    const std::string resolved = visim::cli::ResolveUserPath(config_path);
    VISIM_ASSIGN_OR_RETURN(nlohmann::json j, visim::ReadJsonFile(resolved));
    const bool scene = j.is_object() && j.contains("imu");
    return visim::ReadParams<visim::ImuParams>(scene ? j["imu"] : j, scene ? "imu" : "", resolved);
  }
  visim::ImuParams params;
  params.rate_hz = absl::GetFlag(FLAGS_rate_hz);
  params.gyro_noise = {visim::PluginSpec<visim::NoiseProcess>(
      {{"type", "openvins"},
       {"noise_density", absl::GetFlag(FLAGS_gyro_noise_density)},
       {"random_walk", absl::GetFlag(FLAGS_gyro_random_walk)}})};
  params.accel_noise = {visim::PluginSpec<visim::NoiseProcess>(
      {{"type", "openvins"},
       {"noise_density", absl::GetFlag(FLAGS_accel_noise_density)},
       {"random_walk", absl::GetFlag(FLAGS_accel_random_walk)}})};
  // Through the strict reader, so bad flag values get the same messages as a config file.
  return visim::ReadParams<visim::ImuParams>(visim::WriteParams(params), "", "flags");
}

absl::StatusOr<Signal> Simulate(const visim::ImuParams& params, double duration_s,
                                const visim::ProgressOptions& progress_options) {
  VISIM_ASSIGN_OR_RETURN(
      auto imu,
      visim::Imu::Create(params, visim::RandomStream(absl::GetFlag(FLAGS_seed), "imu0"), 0));
  const double samples = std::floor(duration_s * params.rate_hz);
  if (samples < 10) return absl::InvalidArgumentError("--duration_s gives fewer than 10 samples");
  // Six channels of doubles are held at once (the deviation is computed over the whole record).
  const double memory_bytes = samples * 6 * sizeof(double);
  const double max_memory_bytes = absl::GetFlag(FLAGS_max_memory_gb) * 1e9;
  if (memory_bytes > max_memory_bytes) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "--rate_hz x --duration_s is %.4g samples, about %.3g GB in memory, over the limit of "
        "%.3g GB: shorten --duration_s, lower --rate_hz, or raise --max_memory_gb",
        samples, memory_bytes / 1e9, max_memory_bytes / 1e9));
  }
  const int64_t n = static_cast<int64_t>(samples);
  visim::ImuStaticTrajectory still({0, imu->SampleTime(n - 1)});
  Signal s;
  s.dt = imu->dt();
  s.channels.assign(6, std::vector<double>(n));
  std::vector<visim::ImuSample> batch(4096);
  visim::ProgressReporter progress("allan: simulating", static_cast<double>(n), "samples",
                                   progress_options);
  int64_t done = 0;
  while (done < n) {
    const size_t want = static_cast<size_t>(std::min<int64_t>(batch.size(), n - done));
    VISIM_ASSIGN_OR_RETURN(size_t written,
                           imu->Generate(still, absl::MakeSpan(batch.data(), want)));
    if (written != want) return absl::InternalError("static trajectory ended early");
    for (size_t i = 0; i < want; ++i) {
      for (int a = 0; a < 3; ++a) {
        s.channels[a][done + i] = batch[i].wm[a];
        s.channels[3 + a][done + i] = batch[i].am[a];
      }
    }
    done += static_cast<int64_t>(want);
    progress.Set(static_cast<double>(done));
  }
  progress.Finish();
  s.source = absl::StrCat("simulated static IMU, ", params.rate_hz, " Hz, ", duration_s, " s (", n,
                          " samples), seed ", absl::GetFlag(FLAGS_seed));
  SetConfigured(params, &s);
  return s;
}

// Whether a channel's curve rises over its first decade of averaging times (slope > 0; white
// noise falls at -1/2, a smoothly varying signal rises at +1), as a moving IMU's does.
bool RisesFromTheStart(const std::vector<visim::AllanPoint>& curve) {
  size_t decade = 0;
  while (decade + 1 < curve.size() && curve[decade].tau < 10.0 * curve[0].tau) ++decade;
  return decade > 0 && curve[0].adev > 0.0 && curve[decade].adev > curve[0].adev;
}

// What the fits of the six channels cannot show, one line each for stderr, and the fits marked so
// (the table and the CSV show such a term as "-" / an empty cell, not as a measurement): a curve
// that rises from its shortest averaging time (motion, not noise: nothing of it is resolved), and
// each term the record does not resolve (AllanNoiseFit's *_resolved).
std::vector<std::string> FitWarnings(const std::vector<std::vector<visim::AllanPoint>>& curves,
                                     std::vector<visim::AllanNoiseFit>* fits) {
  std::vector<std::string> warnings;
  std::vector<std::string> no_white, no_walk, no_minimum, rising;
  for (int c = 0; c < 6; ++c) {
    visim::AllanNoiseFit& fit = (*fits)[c];
    if (RisesFromTheStart(curves[c])) {
      rising.push_back(kChannels[c]);
      fit.white_resolved = fit.walk_resolved = fit.minimum_resolved = false;
      continue;
    }
    if (!fit.white_resolved) no_white.push_back(kChannels[c]);
    if (!fit.walk_resolved) no_walk.push_back(kChannels[c]);
    if (!fit.minimum_resolved) no_minimum.push_back(kChannels[c]);
  }
  const double longest_tau = curves[0].empty() ? 0.0 : curves[0].back().tau;
  // One line per kind of problem, naming the channels that have it.
  const auto add = [&warnings](const char* head, const std::vector<std::string>& channels,
                               const std::string& tail) {
    if (!channels.empty())
      warnings.push_back(absl::StrCat(head, absl::StrJoin(channels, ", "), tail));
  };
  add("the deviation of ", rising,
      " rises from the shortest averaging time, as a moving IMU's does: an Allan deviation "
      "describes a static IMU's noise, so none of N, K, B is read from it (shown as -)");
  add("N of ", no_white,
      " is not resolved (shown as -): the fitted white noise dominates the curve at no "
      "well-measured averaging time (a sensor whose white noise is below its quantisation or "
      "its bias)");
  add("K of ", no_walk,
      absl::StrCat(" is not resolved (shown as -): the fitted random walk overtakes the white "
                   "noise at no well-measured averaging time up to ",
                   absl::StrFormat("%.3g", longest_tau),
                   " s (half the record; the last points rest on few clusters), so record longer"));
  add("B of ", no_minimum,
      " is not resolved (shown as -): the curve does not turn up before its last well-measured "
      "averaging time, so it has no minimum to read");
  return warnings;
}

std::string FitCsvPath(const std::string& curve_csv) {
  const std::string suffix = ".csv";
  if (curve_csv.size() > suffix.size() &&
      curve_csv.compare(curve_csv.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return curve_csv.substr(0, curve_csv.size() - suffix.size()) + "_fit.csv";
  }
  return curve_csv + "_fit.csv";
}

int Run(int argc, char** argv) {
  std::vector<std::string> positional;
  if (!visim::cli::ParseFlags(argc, argv, kUsage, &positional)) return kExitBadInput;
  if (!positional.empty()) {
    std::fprintf(stderr, "%s: unexpected argument %s\n\n%s\n", kTool, positional[0].c_str(),
                 kUsage);
    return kExitBadInput;
  }
  const int per_decade = absl::GetFlag(FLAGS_points_per_decade);
  if (per_decade < 1 || per_decade > 100) {
    return visim::cli::Fail(kTool,
                            absl::InvalidArgumentError("--points_per_decade must be in [1, 100]"));
  }
  const auto progress_options = visim::cli::ProgressOptionsFromFlags();
  if (!progress_options.ok()) return visim::cli::Fail(kTool, progress_options.status());
  // The plot's interpreter and script before the long part: a binary copied without its
  // runfiles has no script.
  std::optional<visim::cli::Plotter> plotter;
  if (!absl::GetFlag(FLAGS_plot).empty()) {
    absl::StatusOr<visim::cli::Plotter> found =
        visim::cli::FindPlotter(argv[0], "tools/allan_plot.py", absl::GetFlag(FLAGS_plot_script),
                                absl::GetFlag(FLAGS_python), "--plot=");
    if (!found.ok()) return visim::cli::Fail(kTool, found.status());
    plotter = *std::move(found);
  }
  absl::StatusOr<Signal> signal;
  if (!absl::GetFlag(FLAGS_input_csv).empty()) {
    signal = FromCsv(visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_input_csv)));
    // A log's configuration, when given, fills the "configured" columns to compare with.
    if (signal.ok() && !absl::GetFlag(FLAGS_imu_config).empty()) {
      auto params = SimulationParams();
      if (!params.ok()) return visim::cli::Fail(kTool, params.status());
      SetConfigured(*params, &*signal);
    }
  } else {
    const double duration = absl::GetFlag(FLAGS_duration_s);
    if (!(duration > 0.0 && duration <= 1e7)) {
      return visim::cli::Fail(kTool,
                              absl::InvalidArgumentError("--duration_s must be in (0, 1e7]"));
    }
    auto params = SimulationParams();
    if (!params.ok()) return visim::cli::Fail(kTool, params.status());
    signal = Simulate(*params, duration, *progress_options);
  }
  if (!signal.ok()) return visim::cli::Fail(kTool, signal.status());

  const int64_t n = static_cast<int64_t>(signal->channels[0].size());
  const std::vector<int64_t> sizes = visim::LogSpacedClusterSizes(n, per_decade);
  std::vector<std::vector<visim::AllanPoint>> curves(6);
  std::vector<visim::AllanNoiseFit> fits(6);
  {
    visim::ProgressReporter progress("allan: deviation", 6, "channels", *progress_options);
    for (int c = 0; c < 6; ++c) {
      curves[c] = visim::OverlappingAllanDeviation(signal->channels[c], signal->dt, sizes);
      fits[c] = visim::FitAllanNoise(curves[c]);
      progress.Advance();
    }
  }

  // Before the table: the warnings mark what the table then shows as not resolved.
  const std::vector<std::string> warnings = FitWarnings(curves, &fits);
  std::printf("Allan deviation of %s\n\n", signal->source.c_str());
  std::printf("%12s", "tau [s]");
  for (const char* name : kChannels) std::printf(" %13s", name);
  std::printf("\n");
  for (size_t i = 0; i < curves[0].size(); ++i) {
    std::printf("%12.5g", curves[0][i].tau);
    for (int c = 0; c < 6; ++c) std::printf(" %13.6g", curves[c][i].adev);
    std::printf("\n");
  }
  // N and K are fitted to the curve's -1/2 and +1/2 slopes; B is only derived from its flattest
  // point, so it reads as a bias instability only for an IMU that has one.
  std::printf("\n%-8s %14s %14s %14s %14s %16s %14s %12s\n", "channel", "N (tau=1s)",
              "N configured", "K (tau=3s)", "K configured", "B derived", "B configured",
              "tau_B [s]");
  std::printf("%-8s %14s %14s %14s %14s %16s %14s\n", "", "[u/sqrt(Hz)]", "", "[u/s/sqrt(Hz)]", "",
              "(flat min) [u]", "[u]");
  const auto configured = [&](const double* values, int c) {
    return signal->configured_known ? absl::StrFormat("%.6g", values[c]) : std::string("-");
  };
  const auto configured_b = [&](int c) {
    if (!signal->configured_known) return std::string("-");
    const double b = signal->configured_bias_instability[c];
    return b > 0.0 ? absl::StrFormat("%.6g", b) : std::string("none");
  };
  // A term the record does not resolve is no measurement of it (FitWarnings).
  const auto fitted = [](double v, bool resolved) {
    return resolved ? absl::StrFormat("%.6g", v) : std::string("-");
  };
  for (int c = 0; c < 6; ++c) {
    const visim::AllanNoiseFit& f = fits[c];
    std::printf("%-8s %14s %14s %14s %14s %16s %14s %12s\n", kChannels[c],
                fitted(f.white_density, f.white_resolved).c_str(),
                configured(signal->configured_white, c).c_str(),
                fitted(f.random_walk, f.walk_resolved).c_str(),
                configured(signal->configured_walk, c).c_str(),
                fitted(f.bias_instability, f.minimum_resolved).c_str(), configured_b(c).c_str(),
                fitted(f.bias_instability_tau, f.minimum_resolved).c_str());
  }
  std::printf(
      "B derived: the flat minimum of the curve / 0.664 (read as flicker noise). With B "
      "configured\n"
      "\"none\" it only marks where white noise meets the random walk, not a bias instability.\n"
      "B configured: the steady-state sigma of the noise chain's gauss_markov bias, which the\n"
      "minimum matches only roughly (a Gauss-Markov bias gives a bump, not a floor).\n"
      "\"-\": not known (a log without --imu_config), or not resolved by the record (the warnings\n"
      "say why).\n");
  std::printf("(u = rad/s for gyro, m/s^2 for accel)\n");
  for (const std::string& warning : warnings) {
    std::fprintf(stderr, "%s: warning: %s\n", kTool, warning.c_str());
  }

  const std::string curve_csv = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_out_csv));
  const std::string fit_csv = FitCsvPath(curve_csv);
  {
    std::ofstream out(curve_csv);
    out << "tau_s,m";
    for (const char* name : kChannels) out << "," << name;
    out << "\n";
    for (size_t i = 0; i < curves[0].size(); ++i) {
      out << visim::DoubleText(curves[0][i].tau) << "," << curves[0][i].m;
      for (int c = 0; c < 6; ++c) out << "," << visim::DoubleText(curves[c][i].adev);
      out << "\n";
    }
    std::ofstream fit(fit_csv);
    fit << "channel,white_density,random_walk,bias_instability,bias_instability_tau_s,"
           "configured_white_density,configured_random_walk,configured_bias_instability\n";
    // Empty cells for what is unknown (a log's configuration), not resolved (FitWarnings) or
    // absent (no bias-instability process configured): pandas reads them as NaN.
    const auto resolved = [](double v, bool known) {
      return known ? visim::DoubleText(v) : std::string();
    };
    const bool configured = signal->configured_known;
    for (int c = 0; c < 6; ++c) {
      const visim::AllanNoiseFit& f = fits[c];
      fit << absl::StrJoin({std::string(kChannels[c]), resolved(f.white_density, f.white_resolved),
                            resolved(f.random_walk, f.walk_resolved),
                            resolved(f.bias_instability, f.minimum_resolved),
                            resolved(f.bias_instability_tau, f.minimum_resolved),
                            resolved(signal->configured_white[c], configured),
                            resolved(signal->configured_walk[c], configured),
                            resolved(signal->configured_bias_instability[c],
                                     configured && signal->configured_bias_instability[c] > 0.0)},
                           ",")
          << "\n";
    }
    if (!out || !fit) {
      return visim::cli::Fail(kTool, absl::PermissionDeniedError("cannot write " + curve_csv));
    }
  }
  std::printf("\nwrote %s and %s\n", curve_csv.c_str(), fit_csv.c_str());
  // A plot that fails costs nothing written above; the warning says why.
  if (plotter.has_value()) {
    const std::string png_path = visim::cli::ResolveUserPath(absl::GetFlag(FLAGS_plot));
    std::fflush(stdout);  // the table first, then any message of the script's
    if (const absl::Status plotted = plotter->Run({curve_csv, fit_csv, png_path}); plotted.ok()) {
      std::printf("wrote %s\n", png_path.c_str());
    } else {
      std::fprintf(stderr, "%s: warning: no %s: %s\n", kTool, png_path.c_str(),
                   std::string(plotted.message()).c_str());
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
