// Whether a run goes across MPI ranks (sweep_ranks.hpp); the ranks
// themselves are cli/mpi/sweep_ranks.cpp's.
#include "sweep_ranks.hpp"

#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap::cli {
namespace {

// The number of processes an MPI launcher started, or 0 if none did:
// OpenMPI's and PMI's environment.
int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* value = std::getenv(name)) return std::max(1, std::atoi(value));
  return 0;
}

}  // namespace

RanksOutcome run_if_launched(const RankedRun& run) {
  const int ranks = launcher_world_size();
  if (ranks == 0) return {};
#ifdef ILGAP_WITH_MPI
  return {true, run_on_ranks(run)};
#else
  if (ranks > 1)
    throw InputError(fmt::format(
        "started as one of {} MPI processes, but this ilgap was built without MPI "
        "(configure with -DILGAP_WITH_MPI=ON), so every process would run the whole sweep; "
        "run shards with --shard i/K instead",
        ranks));
  (void)run;
  return {};
#endif
}

std::string format_ranks_report(const std::string& what, const RanksReport& report,
                                const std::filesystem::path& out) {
  return fmt::format("{}: {} trials on {} ranks in {:.1f} s; results in {}\n", what,
                     report.merge.trials, report.ranks, report.seconds, out.string()) +
         format_balance(report.merge);
}

}  // namespace ilgap::cli
