#include "sim/run.h"

#include "absl/strings/str_cat.h"
#include "plugins/status_macros.h"
#include "sim/atomic_file.h"

namespace visim {

absl::StatusOr<RunSummary> RunScene(const SceneParams& scene, const RunOptions& options) {
  VISIM_ASSIGN_OR_RETURN(std::unique_ptr<Trajectory> trajectory,
                         scene.trajectory.Create("trajectory"));
  const TimeRange range = trajectory->valid_range();

  RunSummary summary;
  summary.json["scene"] = scene.name;
  summary.json["built"] = {{"trajectory", scene.trajectory.type()}};
  summary.json["trajectory"] = {{"begin_ns", range.begin},
                                {"end_ns", range.end},
                                {"duration_s", NanosToSeconds(range.duration())}};
  summary.one_line = absl::StrCat("scene \"", scene.name, "\": ", scene.trajectory.type(),
                                  " trajectory, ", NanosToSeconds(range.duration()), " s");

  if (!options.out_dir.empty()) {
    VISIM_ASSIGN_OR_RETURN(StagedDirectory out, StagedDirectory::Create(options.out_dir));
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(out.path() + "/resolved_config.json",
                                              WriteParams(scene).dump(2) + "\n"));
    VISIM_RETURN_IF_ERROR(
        WriteFileAtomically(out.path() + "/summary.json", summary.json.dump(2) + "\n"));
    VISIM_RETURN_IF_ERROR(out.Commit());
  }
  return summary;
}

}  // namespace visim
