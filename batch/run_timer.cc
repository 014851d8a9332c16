#include "batch/run_timer.h"

#include <sys/resource.h>

#include <algorithm>

namespace visim::batch {
namespace {

double Seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
}

StageTimer::StageTimer()
    : cpu_start_(ProcessCpuSeconds()), wall_start_(std::chrono::steady_clock::now()) {}

CpuWall StageTimer::Elapsed() const {
  return {ProcessCpuSeconds() - cpu_start_,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count()};
}

RepeatedTime Summarize(const std::vector<CpuWall>& runs) {
  RepeatedTime out;
  out.repeats = static_cast<int>(runs.size());
  if (runs.empty()) return out;
  std::vector<double> cpu, wall;
  for (const CpuWall& r : runs) {
    cpu.push_back(r.cpu_s);
    wall.push_back(r.wall_s);
  }
  out.cpu_min_s = *std::min_element(cpu.begin(), cpu.end());
  out.wall_min_s = *std::min_element(wall.begin(), wall.end());
  out.cpu_median_s = Median(cpu);
  out.cpu_max_s = *std::max_element(cpu.begin(), cpu.end());
  out.wall_median_s = Median(wall);
  return out;
}

}  // namespace visim::batch
