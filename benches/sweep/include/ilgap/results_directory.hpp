#pragma once
// The output directory of a resumable run (tabular, linear and walker sweeps)
// and its sweep.json stamp: a resumed run must hold the same configuration.
// Its append-only files are append_file.hpp's; the pool that fills them in
// task order is ordered_pool.hpp's.

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "ilgap/sweep_partition.hpp"

namespace ilgap {

// One writer per directory: an advisory flock(2) on DIR/lock, held until the
// object is destroyed (or the process ends, however it ends: the lock of a
// killed run does not outlive it, so a resume is never blocked by it). The
// file holds the holder's PID, for the message of a second writer, which
// gets an InputError naming the directory and that PID.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  DirectoryLock& operator=(DirectoryLock&&) = delete;

 private:
  int fd_ = -1;
};

// Checked before a run creates its directory (require_memory_fits): its
// `rows` result rows, read back for the summaries at about 256 bytes each,
// and `threads` workers holding `thread_bytes` of tables each.
void require_run_fits(double rows, int threads, double thread_bytes);

// Creates `dir` and locks it; InputError if it cannot, if another process
// holds its lock, or if DIR/trials.csv exists and `resume` is false (a
// finished or interrupted sweep is never overwritten). Keep the lock for the
// whole run.
[[nodiscard]] DirectoryLock open_sweep_directory(const std::filesystem::path& dir, bool resume);

// What a shard's sweep.json adds to a whole run's: which shard, the kind of
// run ("sweep", "linear" or "walker": which merge joins it) and what that
// merge needs beyond the configuration to rebuild the run (a walker grid's
// setup; null otherwise). A whole run's stamp has none of them, as before
// shards, so that its directory's files do not change.
struct ShardStamp {
  Shard shard;
  std::string kind;
  nlohmann::json setup;
};

// sweep.json: the version, the configuration document and, for a shard, its ShardStamp.
nlohmann::json sweep_stamp(const nlohmann::json& config_document,
                           const std::optional<ShardStamp>& shard);
// Reads DIR/sweep.json; throws InputError if it is missing or malformed.
nlohmann::json read_stamp(const std::filesystem::path& dir);
// The shard a stamp names (none for a whole sweep); InputError if malformed.
std::optional<Shard> stamp_shard(const nlohmann::json& stamp, const std::filesystem::path& dir);
// The kind of run a shard's stamp names ("sweep" for the tabular shards of
// versions that did not record it).
std::string stamp_kind(const nlohmann::json& stamp);
// Writes the stamp into a new directory, or checks that an existing one holds
// the same configuration (and the same shard); InputError otherwise, and if
// the stamp is missing from a directory with a trials.csv (whose seed and
// configuration it records).
void stamp_or_check(const std::filesystem::path& dir, const nlohmann::json& config_document,
                    const std::optional<ShardStamp>& shard);

}  // namespace ilgap
