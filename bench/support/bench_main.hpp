// The main() of facet's Google Benchmark programs: with no --benchmark_filter on the
// command line, only `default_filter` runs (a short subset; the full matrices take tens
// of minutes).
#pragma once

#include <benchmark/benchmark.h>

#include <string>
#include <string_view>
#include <vector>

namespace facet::bench {

inline int run_benchmarks(int argc, char** argv, const char* default_filter) {
  std::vector<char*> args(argv, argv + argc);
  bool has_filter = false;
  for (int i = 1; i < argc; ++i)
    has_filter = has_filter || std::string_view(argv[i]).starts_with("--benchmark_filter");
  std::string filter_arg = std::string("--benchmark_filter=") + default_filter;
  if (!has_filter) args.push_back(filter_arg.data());
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace facet::bench
