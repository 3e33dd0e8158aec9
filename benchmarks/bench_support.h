#pragma once
// What every benchmark program prints the same way: wall-clock timing with
// median / p95 (nearest rank), and the machine it ran on. Header-only: each
// benchmarks/<name>_bench.cpp is its own program.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tag_amcl {
namespace bench {

using Clock = std::chrono::steady_clock;

inline double MsSince(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

struct Stats {
  double median = 0.0;  // ms
  double p95 = 0.0;     // ms
  double min = 0.0;     // ms
  int reps = 0;
};

inline Stats Summarize(std::vector<double> samples_ms) {
  Stats s;
  if (samples_ms.empty()) return s;
  std::sort(samples_ms.begin(), samples_ms.end());
  const size_t n = samples_ms.size();
  s.reps = static_cast<int>(n);
  s.median = n % 2 ? samples_ms[n / 2] : 0.5 * (samples_ms[n / 2 - 1] + samples_ms[n / 2]);
  // Nearest-rank p95.
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(n)));
  s.p95 = samples_ms[std::min(n - 1, rank == 0 ? 0 : rank - 1)];
  s.min = samples_ms.front();
  return s;
}

// Median/p95 of `reps` calls fn(0 .. reps - 1) (the repetition's index)
// after `warmup` untimed calls fn(0 .. warmup - 1).
template <typename Fn>
Stats TimeIndexed(int reps, int warmup, Fn&& fn) {
  for (int r = 0; r < warmup; ++r) fn(r);
  std::vector<double> samples;
  samples.reserve(reps);
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    fn(r);
    samples.push_back(MsSince(t0, Clock::now()));
  }
  return Summarize(samples);
}

// Median/p95 of `reps` calls of fn() after `warmup` untimed calls.
template <typename Fn>
Stats TimeIt(int reps, int warmup, Fn&& fn) {
  return TimeIndexed(reps, warmup, [&](int) { fn(); });
}

inline std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// The value of the first "key : value" line of /proc/cpuinfo starting with key.
inline std::string CpuInfo(const std::string& key, const std::string& otherwise) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return Trim(line.substr(colon + 1));
    }
  }
  return otherwise;
}

inline std::string CpuModel() { return CpuInfo("model name", "unknown"); }
inline std::string CpuMHz() { return CpuInfo("cpu MHz", "?"); }

inline std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// A benchmark's main: run(argc, argv), or "<program>: <what>" on stderr and
// 1 when it throws.
inline int RunReportingErrors(const char* program, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace bench
}  // namespace tag_amcl
