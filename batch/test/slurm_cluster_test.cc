// A one-node Slurm cluster on localhost (munged, slurmctld, slurmd started by hand as root, with
// all their files in a fresh temporary folder and free ports), a Monte Carlo batch run through
// it as a job array, and the same batch run locally: the two output folders must be identical
// byte for byte (the wall-clock timing files aside). The daemons are stopped
// by PID when the test ends, whether it passed or not.
//
// Needs root and the Debian packages munge, slurmctld, slurmd and slurm-client (scripts/setup.sh);
// without them the test is skipped with the reason. It is tagged local/exclusive: the daemons
// listen on TCP ports and run jobs as root, which the sandbox does not allow.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "batch/test/tree_compare.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

extern char** environ;

namespace visim::batch {
namespace {

namespace fs = std::filesystem;
using testing::CompareTrees;
using testing::ReadFileOrDie;
using testing::WriteFileOrDie;

bool OnPath(const std::string& program) {
  for (const char* dir : {"/usr/sbin", "/usr/bin", "/sbin", "/bin", "/usr/local/bin"}) {
    if (access((std::string(dir) + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// A free TCP port on localhost (the kernel picks it; it is released again before use).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

// Starts `argv` with stdout and stderr into `log`; returns its PID (or -1).
pid_t Spawn(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// Runs a command to completion; its exit code.
int RunToEnd(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = Spawn(argv, log);
  if (pid < 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string Capture(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buf[256];
    while (fgets(buf, sizeof(buf), p) != nullptr) out += buf;
    pclose(p);
  }
  return out;
}

// The daemons of the one-node cluster; the destructor stops them by PID.
class LocalSlurm {
 public:
  explicit LocalSlurm(std::string dir) : dir_(std::move(dir)) {}
  ~LocalSlurm() {
    if (!conf_.empty()) Capture(absl::StrCat("scancel --full --quiet --user=root 2>/dev/null"));
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) Stop(*it);
    fs::remove_all(dir_);
  }

  // Empty on success, else what went wrong with the daemon logs.
  std::string Start() {
    const std::string key = dir_ + "/munge.key", socket = dir_ + "/munge.sock";
    if (RunToEnd({"mungekey", "--create", "--keyfile=" + key}, dir_ + "/mungekey.log") != 0) {
      return "mungekey failed: " + ReadFileOrDie(dir_ + "/mungekey.log");
    }
    // --force: munged refuses to run as root or with its socket in a world-writable /tmp tree.
    Launch({"munged", "--foreground", "--force", "--socket=" + socket, "--key-file=" + key,
            "--pid-file=" + dir_ + "/munged.pid", "--seed-file=" + dir_ + "/munged.seed",
            "--log-file=" + dir_ + "/munged.file.log"},
           dir_ + "/munged.log");
    if (!WaitFor([&] { return fs::exists(socket); })) return "munged did not start: " + Logs();

    const int ctld_port = FreePort();
    int slurmd_port = FreePort();
    while (slurmd_port == ctld_port) slurmd_port = FreePort();
    fs::create_directories(dir_ + "/state");
    fs::create_directories(dir_ + "/spool");
    conf_ = dir_ + "/slurm.conf";
    const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
    WriteFileOrDie(
        conf_,
        absl::StrCat(
            "ClusterName=visimtest\n"
            "SlurmctldHost=localhost\n"
            "SlurmctldPort=",
            ctld_port,
            "\n"
            "SlurmdPort=",
            slurmd_port,
            "\n"
            "SlurmUser=root\nSlurmdUser=root\n"
            "AuthType=auth/munge\nCredType=cred/munge\n"
            "AuthInfo=socket=",
            socket,
            "\n"
            "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
            "StateSaveLocation=",
            dir_, "/state\nSlurmdSpoolDir=", dir_,
            "/spool\n"
            "SlurmctldPidFile=",
            dir_, "/slurmctld.pid\nSlurmdPidFile=", dir_,
            "/slurmd.pid\n"
            "SlurmctldLogFile=",
            dir_,
            "/slurmctld.file.log\n"
            "SlurmdLogFile=",
            dir_,
            "/slurmd.file.log\n"
            "MaxArraySize=100000\n"
            "SchedulerType=sched/backfill\n"
            "SchedulerParameters=batch_sched_delay=0,sched_min_interval=0\n"
            "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
            "ReturnToService=2\nMpiDefault=none\n"
            "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
            "NodeName=localhost CPUs=",
            cpus,
            " State=UNKNOWN\n"
            "PartitionName=visim Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n"));
    setenv("SLURM_CONF", conf_.c_str(), 1);
    Launch({"slurmctld", "-D", "-f", conf_}, dir_ + "/slurmctld.log");
    Launch({"slurmd", "-D", "-f", conf_, "-N", "localhost"}, dir_ + "/slurmd.log");
    if (!WaitFor([&] {
          return Capture("sinfo --noheader --format=%T 2>/dev/null").find("idle") !=
                 std::string::npos;
        })) {
      return "the node did not become idle: " + Logs();
    }
    return "";
  }

  std::string Logs() const {
    std::string out;
    for (const char* name : {"munged.log", "munged.file.log", "slurmctld.log", "slurmctld.file.log",
                             "slurmd.log", "slurmd.file.log"}) {
      const std::string path = dir_ + "/" + name;
      if (fs::exists(path)) out += absl::StrCat("\n--- ", name, "\n", ReadFileOrDie(path));
    }
    return out;
  }

 private:
  void Launch(const std::vector<std::string>& argv, const std::string& log) {
    const pid_t pid = Spawn(argv, log);
    if (pid > 0) pids_.push_back(pid);
  }

  // Polls `ready` for up to 30 s: daemon start-up, not a speed measurement.
  template <typename F>
  static bool WaitFor(F ready) {
    for (int i = 0; i < 300; ++i) {
      if (ready()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  static void Stop(pid_t pid) {
    kill(pid, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      if (waitpid(pid, nullptr, WNOHANG) == pid) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }

  std::string dir_;
  std::string conf_;
  std::vector<pid_t> pids_;
};

std::string Runfile(const std::string& path) {
  const char* srcdir = std::getenv("TEST_SRCDIR");
  return absl::StrCat(srcdir != nullptr ? srcdir : ".", "/visim/", path);
}

TEST(SlurmClusterTest, JobArrayBatchEqualsTheLocalBatchByteForByte) {
  if (getuid() != 0) GTEST_SKIP() << "needs root to start munged, slurmctld and slurmd";
  for (const char* program : {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "sinfo"}) {
    if (!OnPath(program)) {
      GTEST_SKIP() << program << " is not installed (scripts/setup.sh installs Slurm and munge)";
    }
  }
  // A short folder name: munge's socket path must fit into a sockaddr_un.
  char daemon_dir[] = "/tmp/visim_slurm_XXXXXX";
  ASSERT_NE(mkdtemp(daemon_dir), nullptr);
  LocalSlurm slurm(daemon_dir);
  const std::string started = slurm.Start();
  ASSERT_EQ(started, "");

  const char* tmp = std::getenv("TEST_TMPDIR");
  const std::string work = std::string(tmp != nullptr ? tmp : daemon_dir) + "/slurm_batch";
  fs::remove_all(work);
  fs::create_directories(work);
  WriteFileOrDie(work + "/scene.json", R"({
    "name": "slurm_test",
    "trajectory": {"type": "figure_eight", "duration_s": 3.0},
    "imu": {"rate_hz": 400},
    "seeds": {"state_init": 1, "perturb": 2, "measurements": 3}
  })");
  WriteFileOrDie(work + "/sweep.json",
                 R"([{"name": "a", "patch": {}},
                     {"name": "b", "patch": {"trajectory": {"period_s": 7.0}}}])");
  const std::string tool = Runfile("batch/monte_carlo_for_tests");
  const std::vector<std::string> common = {tool, "--config=" + work + "/scene.json",
                                           "--sweep=" + work + "/sweep.json", "--runs=5"};

  std::vector<std::string> local = common;
  local.insert(local.end(), {"--out=" + work + "/local", "--jobs=2"});
  ASSERT_EQ(RunToEnd(local, work + "/local.log"), 0) << ReadFileOrDie(work + "/local.log");

  // 10 runs in blocks of 3: 4 array tasks, at most 2 at a time.
  std::vector<std::string> on_slurm = common;
  on_slurm.insert(on_slurm.end(), {"--out=" + work + "/cluster", "--slurm", "--runs_per_task=3",
                                   "--max_parallel_tasks=2"});
  ASSERT_EQ(RunToEnd(on_slurm, work + "/cluster.log"), 0)
      << ReadFileOrDie(work + "/cluster.log") << slurm.Logs();

  const std::string script = ReadFileOrDie(work + "/cluster/slurm/job.sbatch");
  EXPECT_THAT(script, ::testing::HasSubstr("#SBATCH --array=0-3%2"));
  for (int task = 0; task < 4; ++task) {
    bool found = false;
    for (const auto& e : fs::directory_iterator(work + "/cluster/slurm")) {
      found |=
          e.path().filename().string().find(absl::StrCat("_", task, ".log")) != std::string::npos;
    }
    EXPECT_TRUE(found) << "no log of array task " << task;
  }
  EXPECT_TRUE(fs::exists(work + "/cluster/b/run_0004/summary.json"));
  EXPECT_THAT(CompareTrees(work + "/local", work + "/cluster", {"slurm"}), ::testing::IsEmpty());
}

}  // namespace
}  // namespace visim::batch
