// `dip bench <target> [--repeats N] [--markdown FILE]`: speed figures, median and spread.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <stdexcept>

#include "app/cli/bench_registry.h"
#include "app/cli/command_registry.h"

namespace dipcli {

std::vector<BenchTarget>& BenchTargets() {
  static std::vector<BenchTarget> targets;
  return targets;
}

TimingStats Summarise(std::vector<double> samples_ms) {
  TimingStats s;
  if (samples_ms.empty()) return s;
  std::sort(samples_ms.begin(), samples_ms.end());
  const size_t n = samples_ms.size();
  s.runs = static_cast<int>(n);
  s.min_ms = samples_ms.front();
  s.max_ms = samples_ms.back();
  s.median_ms = n % 2 ? samples_ms[n / 2] : 0.5 * (samples_ms[n / 2 - 1] + samples_ms[n / 2]);
  return s;
}

TimingStats TimeIt(int repeats, const std::function<void()>& fn) {
  fn();  // warm-up
  std::vector<double> samples;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    const auto t1 = std::chrono::steady_clock::now();
    samples.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return Summarise(samples);
}

namespace {

const CommandRegistrar kBench(
    "bench", "Speed benchmarks: dip bench <target> (targets: see --help)",
    [](CLI::App& sub) -> std::function<int()> {
      auto target = std::make_shared<std::string>();
      auto opts = std::make_shared<BenchOptions>();
      std::string names;
      for (const auto& t : BenchTargets()) names += " " + t.name;
      sub.add_option("target", *target, "What to benchmark:" + names)->required();
      sub.add_option("args", opts->args, "Extra arguments for the target");
      sub.add_option("--repeats", opts->repeats, "Timed runs per figure")->check(CLI::PositiveNumber);
      sub.add_option("--markdown", opts->markdown_out, "Append a markdown table to this file");
      return [target, opts]() -> int {
        for (const auto& t : BenchTargets())
          if (t.name == *target) return t.run(*opts);
        throw std::runtime_error("unknown bench target '" + *target + "'");
      };
    });

}  // namespace
}  // namespace dipcli
