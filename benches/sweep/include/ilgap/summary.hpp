#pragma once
// The sweep's summaries: exponent fits with bootstrap CIs beside the theory
// exponents, per-cell constants (metric / rate) and the cross-estimator
// comparison on the mixture, as summary.json and summary.md.

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/sweep_config.hpp"
#include "ilgap/trials_file.hpp"

namespace ilgap {

// Bootstrap replicates of every fit.
inline constexpr int kBootstrapReplicates = 1000;
// An exponent is "consistent" if the theory value is inside the 95% CI or
// within this distance of the estimate.
inline constexpr double kExponentTolerance = 0.1;

nlohmann::json summarise(const SweepConfig& config, const std::vector<TrialRow>& rows);
std::string summary_markdown(const nlohmann::json& summary);
void write_summaries(const SweepConfig& config, const std::filesystem::path& dir,
                     const std::vector<TrialRow>& rows);

}  // namespace ilgap
