// Internal: the report of a benchmark run (docs/evaluation.md describes the format).
#pragma once
#include <string>
#include <vector>

#include "poegrasp/evaluation/evaluation.hpp"

namespace poegrasp::eval::detail {

/// A configuration as run: the request and what it resolved to.
struct ResolvedConfiguration {
  EvalConfiguration request;
  std::string planner_yaml, driver_yaml;  ///< resolved graphs
  std::string planner_file, driver_file;  ///< written copies, relative to the report directory
  std::string hash;                       ///< of everything that decides its results
  std::string shares_plans_with;          ///< the configuration whose plans it reuses ("" if none)
};

struct ReportInput {
  const EvalOptions* options = nullptr;
  std::vector<EvalObject> objects;
  std::vector<ResolvedConfiguration> configurations;
  std::vector<std::uint64_t> seeds;
  std::string model_path;
  bool model_learned = false;
  std::size_t trials_total = 0, trials_run = 0;
  bool interrupted = false;
  double wall_seconds = 0;
};

std::string reportMarkdown(const ReportInput& in, const std::vector<TrialRecord>& records,
                           const std::vector<ConfigSummary>& summaries);
std::string reportJson(const ReportInput& in, const std::vector<TrialRecord>& records,
                       const std::vector<ConfigSummary>& summaries);

}  // namespace poegrasp::eval::detail
