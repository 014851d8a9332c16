#include "batch/shared_truth.h"

#include <signal.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/input_file.h"
#include "base/json_file.h"
#include "base/status_macros.h"
#include "batch/plan.h"
#include "io/atomic_file.h"
#include "sim/run.h"

namespace visim::batch {
namespace {

namespace fs = std::filesystem;

// What the shared folder's own run leaves beside the shared files: its record, not linked.
bool IsRecordFile(const std::string& relative_path) {
  for (const char* name :
       {"summary.json", "resolved_config.json", "timing.json", kSharedManifestName}) {
    if (relative_path == name) return true;
  }
  return false;
}

struct FileDigest {
  uint64_t bytes = 0;
  std::string crc32;  // 8 hex digits
};

// Size and CRC-32 of a file: enough to notice a file that was truncated, replaced or edited (not
// a defence against deliberate forgery, which a batch folder does not need).
absl::StatusOr<FileDigest> Digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open file"));
  std::vector<char> buffer(1 << 20);
  uLong crc = crc32(0L, Z_NULL, 0);
  FileDigest digest;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    if (n <= 0) break;
    crc = crc32(crc, reinterpret_cast<const Bytef*>(buffer.data()), static_cast<uInt>(n));
    digest.bytes += static_cast<uint64_t>(n);
  }
  if (in.bad()) return absl::DataLossError(absl::StrCat(path, ": read failed"));
  digest.crc32 = absl::StrFormat("%08x", static_cast<uint32_t>(crc));
  return digest;
}

// The files below `dir` that its runs link to, as sorted relative paths.
std::vector<std::string> SharedFilesBelow(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (!fs::is_regular_file(entry.symlink_status(ec))) continue;
    const std::string relative = entry.path().lexically_relative(dir).generic_string();
    if (!IsRecordFile(relative)) files.push_back(relative);
  }
  std::sort(files.begin(), files.end());
  return files;
}

absl::StatusOr<nlohmann::json> MakeManifest(const std::string& dir) {
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& relative : SharedFilesBelow(dir)) {
    VISIM_ASSIGN_OR_RETURN(const FileDigest digest, Digest(absl::StrCat(dir, "/", relative)));
    files.push_back({{"path", relative}, {"bytes", digest.bytes}, {"crc32", digest.crc32}});
  }
  return nlohmann::json{
      {"about",
       "files the seeds do not change, written once for the batch; every run folder links to "
       "them (../shared/PATH)"},
      {"files", std::move(files)}};
}

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "host";
  return name;
}

std::string StagingPrefix() { return absl::StrCat(kSharedDirName, ".partial-"); }

// Removes `shared.partial-HOST-PID` folders of processes of this host that no longer exist (a
// batch killed while it wrote its shared files). A folder of another host, or of a live process,
// may still be written and is left alone.
void RemoveStaleStaging(const std::string& batch_dir) {
  const std::string prefix = StagingPrefix() + HostName() + "-";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const fs::directory_entry& entry : fs::directory_iterator(batch_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid != getpid() && kill(pid, 0) != 0 && errno == ESRCH) stale.push_back(entry.path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

// Writes the shared folder from run 0 of the batch, complete with its manifest, and renames it
// into place unless another process was first.
absl::Status WriteSharedTruth(const nlohmann::json& batch_scene, const std::string& batch_dir,
                              const std::atomic<bool>* cancel) {
  const std::string staging =
      absl::StrCat(batch_dir, "/", StagingPrefix(), HostName(), "-", getpid());
  std::error_code ec;
  fs::remove_all(staging, ec);
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(staging));
  const std::string built = absl::StrCat(staging, "/", kSharedDirName);
  absl::Status status = [&]() -> absl::Status {
    constexpr char kWhere[] = "the batch's shared files (run 0)";
    VISIM_ASSIGN_OR_RETURN(SceneParams scene,
                           ReadScene(SceneJsonForRun(batch_scene, 0), kWhere, ""));
    SelectOutputs(OutputShare::kShared, &scene);
    RunOptions options;
    options.out_dir = built;
    options.camera_lookahead = false;
    options.cancel = cancel;
    if (absl::Status ran = RunScene(scene, options).status(); !ran.ok()) {
      return absl::Status(ran.code(), absl::StrCat(kWhere, ": ", ran.message()));
    }
    VISIM_ASSIGN_OR_RETURN(const nlohmann::json manifest, MakeManifest(built));
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(built, "/", kSharedManifestName),
                                              manifest.dump(2) + "\n"));
    const std::string target = absl::StrCat(batch_dir, "/", kSharedDirName);
    if (std::rename(built.c_str(), target.c_str()) != 0 && errno != EEXIST && errno != ENOTEMPTY) {
      return absl::FailedPreconditionError(
          absl::StrCat(target, ": cannot move the shared files into place: ", strerror(errno)));
    }
    return absl::OkStatus();  // ours, or an identical folder another process renamed first
  }();
  fs::remove_all(staging, ec);
  return status;
}

}  // namespace

void SelectOutputs(OutputShare share, SceneParams* scene) {
  const bool shared = share == OutputShare::kShared;
  const bool calibration_shared = !scene->perturbation.enabled;
  std::vector<PluginSpec<OutputSink>> kept;
  for (PluginSpec<OutputSink>& output : scene->outputs) {
    nlohmann::json& config = output.config;
    const std::string type = output.type();
    if (type == "euroc") {
      const std::string columns = config.value("groundtruth_columns", std::string("all"));
      const bool groundtruth = config.value("groundtruth", true);
      if (shared) {
        config["imu"] = false;
        config["features"] = false;
        config["map"] = false;
        config["compression"] = "none";
        config["groundtruth"] = groundtruth && columns != "biases";
        if (columns == "all") config["groundtruth_columns"] = "pose_velocity";
      } else {
        config["frames"] = false;
        config["groundtruth"] = groundtruth && columns != "pose_velocity";
        if (columns == "all") config["groundtruth_columns"] = "biases";
      }
      kept.push_back(std::move(output));
    } else if (type == "tum_groundtruth" || (type == "calibration" && calibration_shared)) {
      if (shared) kept.push_back(std::move(output));
    } else if (!shared) {
      kept.push_back(std::move(output));  // images, bags, custom sinks: assumed seed-dependent
    }
  }
  scene->outputs = std::move(kept);
}

absl::Status VerifySharedTruth(const std::string& batch_dir) {
  const std::string shared = absl::StrCat(batch_dir, "/", kSharedDirName);
  const std::string rewrite =
      absl::StrCat("remove ", shared,
                   " and run the batch again (the same monte_carlo command): "
                   "it is written anew, byte for byte");
  std::error_code ec;
  if (!fs::is_directory(shared, ec)) {
    return absl::FailedPreconditionError(absl::StrCat(
        shared,
        ": missing; every run of this batch links into it. Run the batch again (the same "
        "monte_carlo command) to write it anew, byte for byte"));
  }
  const std::string manifest_path = absl::StrCat(shared, "/", kSharedManifestName);
  absl::StatusOr<nlohmann::json> manifest = ReadJsonFile(manifest_path);
  if (!manifest.ok() || !manifest->contains("files") || !(*manifest)["files"].is_array()) {
    return absl::FailedPreconditionError(
        absl::StrCat(manifest_path,
                     ": missing or unreadable, so the shared files cannot be checked; ", rewrite));
  }
  for (const nlohmann::json& file : (*manifest)["files"]) {
    const std::string path = absl::StrCat(shared, "/", file.value("path", std::string()));
    absl::StatusOr<FileDigest> digest = Digest(path);
    if (!digest.ok()) {
      return absl::FailedPreconditionError(
          absl::StrCat(path, ": missing; every run of this batch links to it (",
                       kSharedManifestName, " lists it); ", rewrite));
    }
    const uint64_t bytes = file.value("bytes", uint64_t{0});
    const std::string crc = file.value("crc32", std::string());
    if (digest->bytes != bytes || digest->crc32 != crc) {
      return absl::FailedPreconditionError(absl::StrCat(
          path, ": changed since the batch wrote it (", digest->bytes, " bytes, CRC-32 ",
          digest->crc32, "; ", kSharedManifestName, " says ", bytes, " bytes, CRC-32 ", crc,
          "), and every run of this batch links to it; ", rewrite));
    }
  }
  return absl::OkStatus();
}

absl::Status EnsureSharedTruth(const nlohmann::json& batch_scene, const std::string& batch_dir,
                               const std::atomic<bool>* cancel) {
  RemoveStaleStaging(batch_dir);
  std::error_code ec;
  if (!fs::exists(absl::StrCat(batch_dir, "/", kSharedDirName), ec)) {
    VISIM_RETURN_IF_ERROR(WriteSharedTruth(batch_scene, batch_dir, cancel));
  }
  return VerifySharedTruth(batch_dir);
}

absl::Status LinkSharedFiles(const std::string& batch_dir, const std::string& run_dir,
                             nlohmann::json* summary) {
  const std::string shared = absl::StrCat(batch_dir, "/", kSharedDirName);
  VISIM_ASSIGN_OR_RETURN(const nlohmann::json manifest,
                         ReadJsonFile(absl::StrCat(shared, "/", kSharedManifestName)));
  std::vector<std::string> linked;
  std::error_code ec;
  for (const nlohmann::json& file : manifest["files"]) {
    const std::string relative = file.value("path", std::string());
    const std::string link = absl::StrCat(run_dir, "/", relative);
    const fs::file_status status = fs::symlink_status(link, ec);
    if (fs::exists(status)) {
      // The run wrote this file too (a camera's sensor.yaml): link it only if it is the same.
      if (!fs::is_regular_file(status)) continue;
      VISIM_ASSIGN_OR_RETURN(const std::string mine, ReadWholeFile(link));
      VISIM_ASSIGN_OR_RETURN(const std::string theirs,
                             ReadWholeFile(absl::StrCat(shared, "/", relative)));
      if (mine != theirs) continue;
      fs::remove(link, ec);
    }
    std::string target;
    for (char c : relative) {
      if (c == '/') target += "../";
    }
    absl::StrAppend(&target, "../", kSharedDirName, "/", relative);
    fs::create_directories(fs::path(link).parent_path(), ec);
    fs::create_symlink(target, link, ec);
    if (ec) {
      return absl::FailedPreconditionError(
          absl::StrCat(link, ": cannot link to ", target, ": ", ec.message()));
    }
    linked.push_back(relative);
  }
  // The run's summary.json lists the outputs the run wrote; it also names the files it links to,
  // so that a run folder read on its own says where the rest of its data is.
  if (!linked.empty()) {
    (*summary)["shared_files"] = {{"folder", absl::StrCat("../", kSharedDirName)},
                                  {"paths", std::move(linked)}};
  }
  return absl::OkStatus();
}

}  // namespace visim::batch
