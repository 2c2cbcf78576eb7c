#pragma once
// `dip bench <target>`: each benchmark file registers a target with a BenchRegistrar.
#include <functional>
#include <string>
#include <vector>

namespace dipcli {

struct BenchOptions {
  int repeats = 5;            // timed runs; the median and spread are reported
  std::string markdown_out;   // if set, append the results table to this file
  std::vector<std::string> args;  // extra arguments after the target name
};

struct BenchTarget {
  std::string name;
  std::string help;
  std::function<int(const BenchOptions&)> run;
};

std::vector<BenchTarget>& BenchTargets();

struct BenchRegistrar {
  BenchRegistrar(std::string name, std::string help, std::function<int(const BenchOptions&)> run) {
    BenchTargets().push_back({std::move(name), std::move(help), std::move(run)});
  }
};

// Median and spread of timings, in milliseconds.
struct TimingStats {
  double median_ms = 0, min_ms = 0, max_ms = 0;
  int runs = 0;
};
TimingStats Summarise(std::vector<double> samples_ms);

// Runs fn `repeats` times (after one warm-up) and returns the timing statistics.
TimingStats TimeIt(int repeats, const std::function<void()>& fn);

}  // namespace dipcli
