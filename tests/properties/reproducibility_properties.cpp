// Reproducibility (docs/conventions.md, "Randomness"): the same seed gives the same
// dataset, and a sweep writes the same trials.csv for 1 and 2 threads.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <rapidcheck/catch.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/sweep_config.hpp"

using namespace ilgap;
using namespace ilgap::prop;
namespace fs = std::filesystem;

namespace {

// max over trajectories of their probability under π^E, by a max-product
// forward pass: m_0 = ρ, m_{t+1}(s') = max_s m_t(s) P_t(s' | s, π^E_t(s)).
double most_likely_trajectory(const TabularMDP& mdp) {
  Eigen::VectorXd m = mdp.initial();
  for (int t = 0; t + 1 < mdp.horizon(); ++t) {
    Eigen::VectorXd next = Eigen::VectorXd::Zero(mdp.states());
    for (int s = 0; s < mdp.states(); ++s)
      for (const auto& succ : mdp.transitions(t).successors(s, mdp.expert_action(t, s)))
        next(succ.state) = std::max(next(succ.state), m(s) * succ.probability);
    m = next;
  }
  return m.maxCoeff();
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// The sweep runner fsyncs its files; on tmpfs (/dev/shm) that costs nothing.
fs::path scratch_root() {
  std::error_code error;
  if (fs::is_directory("/dev/shm", error) && ::access("/dev/shm", W_OK) == 0) return "/dev/shm";
  return fs::temp_directory_path();
}

// A fresh scratch directory, removed on exit.
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = scratch_root() /
           fmt::format("ilgap-prop-sweep-{}-{}", static_cast<long>(::getpid()), counter++);
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// A small random sweep: one or two grids (random, mm-lower-bound or
// bc-lower-bound), one or two horizons and N each, 1–3 trials, a non-empty
// subset of {bc, mm, re}, random options (split, exact or sampled replay and
// its seed, second term, BC fallback). N ≥ 2 so that RE can split.
nlohmann::json pick_sweep_document() {
  using nlohmann::json;
  json doc;
  doc["name"] = "property";
  doc["seed"] = *rc::gen::inRange(0, 1 << 30);
  doc["trials"] = *rc::gen::inRange(1, 4);
  json estimators = json::array();
  const int mask = *rc::gen::inRange(1, 8);
  for (int i = 0; i < 3; ++i)
    if (mask & (1 << i))
      estimators.push_back(std::vector<std::string>{"bc", "mm", "re"}[static_cast<std::size_t>(i)]);
  doc["estimators"] = estimators;
  json options;
  options["split"] = *rc::gen::element(0.25, 0.5, 0.75);
  if (*rc::gen::arbitrary<bool>())
    options["replay"] = "exact";
  else
    options["replay"] = *rc::gen::inRange(1, 9);
  options["replay_seed"] = *rc::gen::inRange(0, 1 << 30);
  options["re_second_term"] = *rc::gen::element(std::string("d2"), std::string("all"));
  const int fallback = *rc::gen::inRange(-1, 2);
  if (fallback < 0)
    options["bc_fallback"] = "uniform";
  else
    options["bc_fallback"] = fallback;
  doc["options"] = options;
  json grids = json::array();
  const int grid_count = *rc::gen::inRange(1, 3);
  for (int g = 0; g < grid_count; ++g) {
    json grid;
    const int kind = *rc::gen::inRange(0, 3);
    const int min_h = kind == 1 ? 4 : 1;
    std::vector<int> horizons{*rc::gen::inRange(min_h, min_h + 4)};
    if (*rc::gen::arbitrary<bool>()) horizons.push_back(horizons[0] + 1);
    std::vector<int> ns{*rc::gen::inRange(2, 16)};
    if (*rc::gen::arbitrary<bool>()) ns.push_back(ns[0] + *rc::gen::inRange(1, 10));
    if (kind == 0) {
      grid["instance"] = "random";
      grid["states"] = *rc::gen::inRange(2, 5);
      grid["actions"] = *rc::gen::inRange(2, 4);
      grid["instance_seed"] = *rc::gen::inRange(0, 1000);
    } else if (kind == 1) {
      grid["instance"] = "mm-lower-bound";
    } else {
      grid["instance"] = "bc-lower-bound";
      grid["states"] = *rc::gen::inRange(2, 4);
      grid["actions"] = 2;
    }
    grid["horizons"] = horizons;
    grid["n"] = ns;
    grids.push_back(grid);
  }
  doc["grids"] = grids;
  return doc;
}

}  // namespace

// Reproducibility, datasets: sample_dataset(mdp, N, Rng(seed)) is a function of
// (mdp, N, seed): two calls with equal seeds, on the MDP and on a second build
// of the same spec, give equal datasets. Different seeds give different
// datasets unless the instance is degenerate, stated exactly: with q the
// largest probability of one expert trajectory (a max-product forward pass),
//   - q = 1 (a deterministic expert rollout): every seed gives the same dataset;
//   - q < 1: treating two mt19937_64 streams of different seeds as independent,
//     Pr(equal datasets) = Σ_D p(D)² ≤ max_D p(D) = q^N. The generator's weights
//     are integers in [0, 8], so q ≤ 8/9 then, and the property draws
//     N = ⌈ln(1e-9)/ln q⌉ ≤ 176 trajectories so that a spurious failure has
//     probability ≤ 1e-9 per case.
TEST_CASE(
    "reproducibility: the same seed gives the same dataset, and different seeds differ unless q = "
    "1",
    "[property][reproducibility]") {
  rc::prop("random instances, N and seeds", [] {
    const InstanceSpec spec = *tabular_spec();
    const TabularMDP mdp = build_mdp(spec);
    const TabularMDP rebuilt = build_mdp(spec);
    const int n = *rc::gen::inRange(1, 41);
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    const auto other_seed = *rc::gen::distinctFrom(seed);
    const Dataset first = sample_expert_data(mdp, n, seed);
    RC_ASSERT(first.size() == n);
    RC_ASSERT(first.horizon() == mdp.horizon());
    RC_ASSERT(first == sample_expert_data(mdp, n, seed));
    RC_ASSERT(first == sample_expert_data(rebuilt, n, seed));

    const double q = most_likely_trajectory(mdp);
    RC_LOG() << "most likely expert trajectory has probability q = " << q << "\n";
    if (q >= 1.0 - 1e-12) {
      RC_TAG("deterministic rollout");
      RC_ASSERT(first == sample_expert_data(mdp, n, other_seed));
    } else {
      RC_ASSERT(q <= 8.0 / 9.0 + 1e-12);
      const int long_n = static_cast<int>(std::ceil(std::log(1e-9) / std::log(q)));
      RC_LOG() << "N for the collision bound q^N <= 1e-9: " << long_n << "\n";
      const Dataset a = sample_expert_data(mdp, long_n, seed);
      const Dataset b = sample_expert_data(mdp, long_n, other_seed);
      RC_ASSERT(a == sample_expert_data(mdp, long_n, seed));
      RC_ASSERT(!(a == b));
    }
  });
}

// Reproducibility, sweeps (docs/conventions.md, "Randomness": bit-identical for any thread
// count): ilgap::run_sweep on a small random configuration (parse_sweep_config
// of a generated JSON document) writes byte-identical trials.csv and
// failures.csv with 1 and with 2 threads, into two fresh temporary directories.
TEST_CASE("reproducibility: a sweep writes the same trials.csv for 1 and 2 threads",
          "[property][reproducibility][sweep]") {
  rc::prop("small random sweep configurations", [] {
    const nlohmann::json document = pick_sweep_document();
    RC_LOG() << "config: " << document.dump() << "\n";
    const SweepConfig config = parse_sweep_config(document, "property");
    TempDir one, two;
    SweepRunOptions options;
    options.progress = false;
    options.out = one.path;
    options.threads = 1;
    const SweepReport report_one = run_sweep(config, options);
    options.out = two.path;
    options.threads = 2;
    const SweepReport report_two = run_sweep(config, options);
    RC_ASSERT(report_one.trials == report_two.trials);
    const std::string trials_one = read_bytes(one.path / "trials.csv");
    const std::string trials_two = read_bytes(two.path / "trials.csv");
    // Header plus one row per (trial, estimator), unless a trial failed.
    RC_ASSERT(trials_one.find('\n') != std::string::npos);
    RC_LOG() << "trials.csv (1 thread):\n" << trials_one;
    RC_ASSERT(trials_one == trials_two);
    RC_ASSERT(read_bytes(one.path / "failures.csv") == read_bytes(two.path / "failures.csv"));
  });
}
