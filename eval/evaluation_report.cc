#include "eval/evaluation_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "io/text_writer.h"
#include "trajectory/decimal_time.h"

namespace visim::eval {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Shortest text that reads back to the same double; empty for NaN (no value).
std::string Number(double v) {
  if (std::isnan(v)) return "";
  return DoubleText(v);
}

absl::Status WriteText(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::trunc);
  if (!file.is_open()) return absl::PermissionDeniedError(absl::StrCat("cannot write ", path));
  file << text;
  file.close();
  if (!file) return absl::DataLossError(absl::StrCat("error writing ", path));
  return absl::OkStatus();
}

// JSON has no NaN; a missing value is null.
nlohmann::json JsonNumber(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

nlohmann::json NullUnless(bool known, double value) {
  return known ? JsonNumber(value) : nlohmann::json(nullptr);
}

nlohmann::json SummaryToJson(const Summary& s) {
  return {{"count", s.count},           {"rmse", JsonNumber(s.rmse)},
          {"mean", JsonNumber(s.mean)}, {"median", JsonNumber(s.median)},
          {"std", JsonNumber(s.std)},   {"min", JsonNumber(s.min)},
          {"max", JsonNumber(s.max)}};
}

nlohmann::json TransformToJson(const SimilarityTransform& transform) {
  const Eigen::Quaterniond q(transform.R);
  return {{"q_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"t", {transform.t.x(), transform.t.y(), transform.t.z()}},
          {"scale", transform.s}};
}

// The statistics runs.csv gives beside each RMSE column, as column-name suffixes.
constexpr const char* kStatisticColumns[] = {"mean", "median", "std", "max"};

void AppendStatistics(const Summary& s, bool known, std::string* row) {
  for (double v : {s.mean, s.median, s.std, s.max}) {
    absl::StrAppend(row, ",", known ? Number(v) : "");
  }
}

void AppendStatisticNames(const std::string& column, std::vector<std::string>* header) {
  for (const char* statistic : kStatisticColumns) {
    header->push_back(absl::StrCat(column, "_", statistic));
  }
}

// What the NEES bounds of one run mean, for summary.json and the table.
constexpr char kIndependenceNote[] =
    "the chi-square bounds of a time-averaged NEES assume independent samples; consecutive "
    "filter errors are correlated, so these bounds are too narrow and are not a consistency "
    "test. The test is across Monte Carlo runs at each stamp (give several --est): ANEES(t) of N "
    "runs has chi2(3N)/N bounds whatever the correlation in time.";

}  // namespace

absl::Status WriteErrorSeriesCsv(const std::string& path, const RunEvaluation& run) {
  const std::vector<ErrorSample>& series = run.series;
  std::string text =
      "t,t_rel,pos_err_x,pos_err_y,pos_err_z,pos_err,ori_err_x,ori_err_y,ori_err_z,ori_err,"
      "pos_sigma_x,pos_sigma_y,pos_sigma_z,ori_sigma_x,ori_sigma_y,ori_sigma_z,nees_pos,"
      "nees_ori,gt_x,gt_y,gt_z,est_x,est_y,est_z,nees_pos_err_x,nees_pos_err_y,nees_pos_err_z,"
      "nees_ori_err_x,nees_ori_err_y,nees_ori_err_z\n";
  const TimeNs t0 = series.empty() ? 0 : series.front().t;
  for (size_t i = 0; i < series.size(); ++i) {
    const ErrorSample& s = series[i];
    const Eigen::Vector3d ori = s.orientation_error * kRadToDeg;
    const Eigen::Vector3d ori_sigma = s.orientation_sigma * kRadToDeg;
    absl::StrAppend(&text, FormatDecimalSeconds(s.t), ",", FormatDecimalSeconds(s.t - t0));
    for (int k = 0; k < 3; ++k) absl::StrAppend(&text, ",", Number(s.position_error(k)));
    absl::StrAppend(&text, ",", Number(s.position_error.norm()));
    for (int k = 0; k < 3; ++k) absl::StrAppend(&text, ",", Number(ori(k)));
    absl::StrAppend(&text, ",", Number(ori.norm()));
    for (int k = 0; k < 3; ++k) absl::StrAppend(&text, ",", Number(s.position_sigma(k)));
    for (int k = 0; k < 3; ++k) absl::StrAppend(&text, ",", Number(ori_sigma(k)));
    absl::StrAppend(&text, ",", Number(s.nees_position), ",", Number(s.nees_orientation));
    for (const StampedPose* pose : {&run.matched.gt[i], &run.matched.est[i]}) {
      for (int k = 0; k < 3; ++k) absl::StrAppend(&text, ",", Number(pose->p_GI(k)));
    }
    const bool consistency = !run.nees_series.empty();
    const Eigen::Vector3d nees_pos =
        consistency ? run.nees_series[i].position_error : Eigen::Vector3d::Constant(std::nan(""));
    const Eigen::Vector3d nees_ori =
        consistency ? Eigen::Vector3d(run.nees_series[i].orientation_error * kRadToDeg)
                    : Eigen::Vector3d::Constant(std::nan(""));
    for (int k = 0; k < 3; ++k) absl::StrAppend(&text, ",", Number(nees_pos(k)));
    for (int k = 0; k < 3; ++k) absl::StrAppend(&text, ",", Number(nees_ori(k)));
    absl::StrAppend(&text, "\n");
  }
  return WriteText(path, text);
}

absl::Status WriteAneesCsv(const std::string& path, const AneesSeries& anees) {
  std::string text = "t,t_rel,anees_pos,anees_ori,lower,upper\n";
  const TimeNs t0 = anees.t.empty() ? 0 : anees.t.front();
  for (size_t i = 0; i < anees.t.size(); ++i) {
    absl::StrAppend(&text, FormatDecimalSeconds(anees.t[i]), ",",
                    FormatDecimalSeconds(anees.t[i] - t0), ",", Number(anees.position[i]), ",",
                    Number(anees.orientation[i]), ",", Number(anees.per_time_bounds.lower), ",",
                    Number(anees.per_time_bounds.upper), "\n");
  }
  return WriteText(path, text);
}

absl::Status WriteRunsCsv(const std::string& path, absl::Span<const std::string> names,
                          absl::Span<const RunEvaluation> runs) {
  std::vector<std::string> header = {"run",       "file",        "poses", "matched",
                                     "ate_pos_m", "ate_ori_deg", "scale"};
  if (!runs.empty()) {
    for (const RpeResult& rpe : runs.front().rpe) {
      const std::string length = absl::StrFormat("%g", rpe.length_m);
      header.push_back(absl::StrCat("rpe_pos_m_", length));
      header.push_back(absl::StrCat("rpe_ori_deg_", length));
    }
  }
  header.push_back("nees_pos");
  header.push_back("nees_ori");
  AppendStatisticNames("ate_pos_m", &header);
  AppendStatisticNames("ate_ori_deg", &header);
  if (!runs.empty()) {
    for (const RpeResult& rpe : runs.front().rpe) {
      const std::string length = absl::StrFormat("%g", rpe.length_m);
      AppendStatisticNames(absl::StrCat("rpe_pos_m_", length), &header);
      AppendStatisticNames(absl::StrCat("rpe_ori_deg_", length), &header);
    }
  }
  std::string text = absl::StrCat(absl::StrJoin(header, ","), "\n");
  for (size_t r = 0; r < runs.size(); ++r) {
    const RunEvaluation& run = runs[r];
    // A file name with a comma or quote is quoted as CSV wants.
    std::string file = names[r];
    if (file.find_first_of(",\"") != std::string::npos) {
      std::string quoted = "\"";
      for (char c : file) absl::StrAppend(&quoted, c == '"' ? "\"\"" : std::string(1, c));
      file = quoted + "\"";
    }
    absl::StrAppend(&text, r, ",", file, ",", run.estimate_poses, ",", run.matched.gt.size(), ",",
                    Number(run.ate.position_rmse_m), ",", Number(run.ate.orientation_rmse_deg), ",",
                    Number(run.alignment.s));
    for (const RpeResult& rpe : run.rpe) {
      const bool any = rpe.segments > 0;
      absl::StrAppend(&text, ",", any ? Number(rpe.position_rmse_m) : "", ",",
                      any ? Number(rpe.orientation_rmse_deg) : "");
    }
    absl::StrAppend(&text, ",", run.has_nees ? Number(run.nees.mean_position) : "", ",",
                    run.has_nees ? Number(run.nees.mean_orientation) : "");
    AppendStatistics(run.ate.position_m, true, &text);
    AppendStatistics(run.ate.orientation_deg, true, &text);
    for (const RpeResult& rpe : run.rpe) {
      AppendStatistics(rpe.position_m, rpe.segments > 0, &text);
      AppendStatistics(rpe.orientation_deg, rpe.segments > 0, &text);
    }
    absl::StrAppend(&text, "\n");
  }
  return WriteText(path, text);
}

nlohmann::json SummaryJson(absl::Span<const std::string> names,
                           absl::Span<const RunEvaluation> runs, const MonteCarloResult& aggregate,
                           const EvaluationOptions& options) {
  nlohmann::json json;
  json["options"] = {{"alignment", AlignmentMethodName(options.alignment)},
                     {"nees_alignment", AlignmentMethodName(options.nees_alignment)},
                     {"max_time_difference_s", NanosToSeconds(options.max_time_difference)},
                     {"rpe_lengths_m", options.rpe_lengths_m},
                     {"rpe_tolerance_m", options.rpe_tolerance_m},
                     {"confidence", options.confidence}};
  nlohmann::json run_list = nlohmann::json::array();
  for (size_t r = 0; r < runs.size(); ++r) {
    const RunEvaluation& run = runs[r];
    nlohmann::json j;
    j["file"] = names[r];
    j["poses"] = run.estimate_poses;
    j["ground_truth_poses"] = run.ground_truth_poses;
    j["matched"] = run.matched.gt.size();
    j["alignment"] = TransformToJson(run.alignment);
    if (!run.warnings.empty()) j["warnings"] = run.warnings;
    j["ate"] = {{"position_rmse_m", run.ate.position_rmse_m},
                {"orientation_rmse_deg", run.ate.orientation_rmse_deg},
                {"position_m", SummaryToJson(run.ate.position_m)},
                {"orientation_deg", SummaryToJson(run.ate.orientation_deg)}};
    nlohmann::json rpe = nlohmann::json::array();
    for (const RpeResult& r_ : run.rpe) {
      // No segment of this length: the errors are unknown, not zero (runs.csv leaves them
      // empty likewise).
      const bool any = r_.segments > 0;
      rpe.push_back({{"length_m", r_.length_m},
                     {"segments", r_.segments},
                     {"position_mean_m", NullUnless(any, r_.position_mean_m)},
                     {"position_rmse_m", NullUnless(any, r_.position_rmse_m)},
                     {"orientation_mean_deg", NullUnless(any, r_.orientation_mean_deg)},
                     {"orientation_rmse_deg", NullUnless(any, r_.orientation_rmse_deg)}});
      rpe.back()["position_m"] = any ? SummaryToJson(r_.position_m) : nlohmann::json(nullptr);
      rpe.back()["orientation_deg"] =
          any ? SummaryToJson(r_.orientation_deg) : nlohmann::json(nullptr);
    }
    j["rpe"] = rpe;
    if (run.has_nees) {
      j["nees"] = {{"samples", run.nees.samples},
                   {"alignment", AlignmentMethodName(options.nees_alignment)},
                   {"alignment_transform", TransformToJson(run.nees_alignment)},
                   {"mean_position", run.nees.mean_position},
                   {"mean_orientation", run.nees.mean_orientation},
                   {"bounds", {run.nees.bounds.lower, run.nees.bounds.upper}},
                   {"bounds_assume_independent_samples", true},
                   {"note", kIndependenceNote}};
    } else {
      j["nees"] = nullptr;
    }
    run_list.push_back(j);
  }
  json["runs"] = run_list;

  nlohmann::json agg;
  agg["runs"] = aggregate.runs;
  agg["ate_position_m"] = SummaryToJson(aggregate.ate_position_m);
  agg["ate_orientation_deg"] = SummaryToJson(aggregate.ate_orientation_deg);
  nlohmann::json rpe = nlohmann::json::array();
  for (const MonteCarloRpe& r : aggregate.rpe) {
    // No run had a segment of this length: null rather than statistics of nothing.
    const bool any = r.position_rmse_m.count > 0;
    rpe.push_back(
        {{"length_m", r.length_m},
         {"position_rmse_m", any ? SummaryToJson(r.position_rmse_m) : nlohmann::json(nullptr)},
         {"orientation_rmse_deg",
          any ? SummaryToJson(r.orientation_rmse_deg) : nlohmann::json(nullptr)}});
  }
  agg["rpe"] = rpe;
  if (aggregate.has_nees) {
    const AneesSeries& a = aggregate.anees;
    agg["anees"] = {{"stamps", a.t.size()},
                    {"consistency_test",
                     "per stamp: ANEES(t) over the runs within per_time_bounds (chi2(3N)/N); "
                     "about `confidence` of the stamps inside for a consistent estimator"},
                    {"per_time_bounds", {a.per_time_bounds.lower, a.per_time_bounds.upper}},
                    {"position_inside_fraction", a.position_inside_fraction},
                    {"orientation_inside_fraction", a.orientation_inside_fraction},
                    {"mean_position", a.mean_position},
                    {"mean_orientation", a.mean_orientation},
                    {"mean_bounds", {a.mean_bounds.lower, a.mean_bounds.upper}},
                    {"mean_bounds_assume_independent_samples", true}};
  } else {
    agg["anees"] = nullptr;
  }
  json["aggregate"] = agg;
  return json;
}

std::string FormatTable(absl::Span<const std::string> names, absl::Span<const RunEvaluation> runs,
                        const MonteCarloResult& aggregate) {
  std::string out;
  absl::StrAppend(
      &out, absl::StrFormat("%-4s %7s %10s %11s", "run", "matched", "ATE pos[m]", "ATE ori[deg]"));
  if (!runs.empty()) {
    for (const RpeResult& rpe : runs.front().rpe) {
      absl::StrAppend(&out,
                      absl::StrFormat(" %15s", absl::StrFormat("RPE %gm [m/deg]", rpe.length_m)));
    }
  }
  absl::StrAppend(&out, absl::StrFormat(" %9s %9s  %s\n", "NEES pos", "NEES ori", "file"));
  for (size_t r = 0; r < runs.size(); ++r) {
    const RunEvaluation& run = runs[r];
    absl::StrAppend(&out, absl::StrFormat("%-4d %7d %10.4f %11.4f", r, run.matched.gt.size(),
                                          run.ate.position_rmse_m, run.ate.orientation_rmse_deg));
    for (const RpeResult& rpe : run.rpe) {
      if (rpe.segments == 0) {
        absl::StrAppend(&out, absl::StrFormat(" %15s", "-"));
      } else {
        absl::StrAppend(&out,
                        absl::StrFormat(" %15s", absl::StrFormat("%.3f/%.3f", rpe.position_rmse_m,
                                                                 rpe.orientation_rmse_deg)));
      }
    }
    if (run.has_nees) {
      absl::StrAppend(
          &out, absl::StrFormat(" %9.3f %9.3f", run.nees.mean_position, run.nees.mean_orientation));
    } else {
      absl::StrAppend(&out, absl::StrFormat(" %9s %9s", "-", "-"));
    }
    absl::StrAppend(&out, "  ", names[r], "\n");
  }
  if (runs.size() == 1 && runs.front().has_nees) {
    const NeesBounds& b = runs.front().nees.bounds;
    absl::StrAppend(&out,
                    absl::StrFormat("NEES bounds of the time average if the samples were "
                                    "independent: [%.3f, %.3f], dimension 3.\n",
                                    b.lower, b.upper),
                    "Note: ", kIndependenceNote, "\n");
  }
  if (runs.size() > 1) {
    absl::StrAppend(
        &out, absl::StrFormat("over %d runs: ATE pos mean %.4f median %.4f m; ATE ori mean %.4f "
                              "median %.4f deg\n",
                              aggregate.runs, aggregate.ate_position_m.mean,
                              aggregate.ate_position_m.median, aggregate.ate_orientation_deg.mean,
                              aggregate.ate_orientation_deg.median));
    for (const MonteCarloRpe& rpe : aggregate.rpe) {
      if (rpe.position_rmse_m.count == 0) continue;
      absl::StrAppend(
          &out, absl::StrFormat("  RPE %gm: pos mean %.4f median %.4f m; ori mean "
                                "%.4f median %.4f deg (%d runs)\n",
                                rpe.length_m, rpe.position_rmse_m.mean, rpe.position_rmse_m.median,
                                rpe.orientation_rmse_deg.mean, rpe.orientation_rmse_deg.median,
                                rpe.position_rmse_m.count));
    }
    if (aggregate.has_nees) {
      const AneesSeries& a = aggregate.anees;
      absl::StrAppend(
          &out,
          absl::StrFormat("  consistency test, across the %d runs at each of %d stamps: ANEES(t) "
                          "within [%.3f, %.3f] at pos %.1f%% ori %.1f%% of the stamps (about "
                          "%.0f%% if consistent)\n",
                          runs.size(), a.t.size(), a.per_time_bounds.lower, a.per_time_bounds.upper,
                          100.0 * a.position_inside_fraction, 100.0 * a.orientation_inside_fraction,
                          100.0 * a.confidence),
          absl::StrFormat("  ANEES time mean: pos %.3f ori %.3f (bounds [%.3f, %.3f] if all "
                          "samples were independent, which filter errors are not)\n",
                          a.mean_position, a.mean_orientation, a.mean_bounds.lower,
                          a.mean_bounds.upper));
    }
  }
  return out;
}

}  // namespace visim::eval
