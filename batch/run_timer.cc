#include "batch/run_timer.h"

#include <algorithm>

namespace visim::batch {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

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
