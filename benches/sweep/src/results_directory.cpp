// A run's output directory and its stamp (results_directory.hpp).
#include "ilgap/results_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/mdp.hpp"

namespace ilgap {

namespace fs = std::filesystem;

// The lock file is written in place, not through write_file_atomically: the
// lock belongs to the file's inode, which a rename would replace, and its
// content (a PID) is only what a message quotes.
DirectoryLock::DirectoryLock(const fs::path& dir) {
  const auto path = dir / "lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0)
    throw IoError(
        fmt::format("{}: cannot open the lock file: {}", path.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    std::array<char, 32> text{};
    const auto length = ::pread(fd_, text.data(), text.size() - 1, 0);
    std::string holder(text.data(), length > 0 ? static_cast<std::size_t>(length) : 0);
    while (!holder.empty() && holder.back() == '\n') holder.pop_back();
    ::close(fd_);
    if (error != EWOULDBLOCK)
      throw IoError(fmt::format("{}: cannot lock: {}", path.string(), std::strerror(error)));
    throw InputError(fmt::format(
        "{}: another ilgap process{} is writing this directory; wait for it to end, or choose "
        "another --out",
        dir.string(), holder.empty() ? std::string() : " (PID " + holder + ")"));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
    throw IoError(fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

void require_run_fits(double rows, int threads, double thread_bytes) {
  require_memory_fits(fmt::format("{:.0f} result rows (trials x cells x estimators)", rows),
                      256.0 * rows, " to summarise");
  require_memory_fits(fmt::format("--threads {}", threads), threads * thread_bytes,
                      " of trial tables (an estimated 16 tables of H x S x A per worker)");
}

DirectoryLock open_sweep_directory(const fs::path& dir, bool resume) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", dir.string(), error.message()));
  DirectoryLock lock(dir);
  const auto trials_path = dir / "trials.csv";
  if (fs::exists(trials_path) && !resume)
    throw InputError(fmt::format(
        "{}: exists; pass --resume to continue it, or choose another --out", trials_path.string()));
  return lock;
}

nlohmann::json sweep_stamp(const nlohmann::json& config_document,
                           const std::optional<ShardStamp>& shard) {
  nlohmann::json stamp = {{"ilgap_version", ILGAP_VERSION}, {"config", config_document}};
  if (shard) {
    stamp["shard"] = {{"index", shard->shard.index}, {"count", shard->shard.count}};
    stamp["kind"] = shard->kind;
    if (!shard->setup.is_null()) stamp["setup"] = shard->setup;
  }
  return stamp;
}

nlohmann::json read_stamp(const fs::path& dir) {
  const auto path = dir / "sweep.json";
  if (!fs::exists(path))
    throw InputError(fmt::format("{}: missing; not a sweep directory", path.string()));
  return read_json_file(path);
}

std::optional<Shard> stamp_shard(const nlohmann::json& stamp, const fs::path& dir) {
  if (!stamp.is_object() || !stamp.contains("shard")) return std::nullopt;
  const auto& shard = stamp["shard"];
  if (!shard.is_object() || !shard.value("index", nlohmann::json()).is_number_integer() ||
      !shard.value("count", nlohmann::json()).is_number_integer())
    throw InputError(fmt::format("{}: shard: expected {{\"index\": i, \"count\": K}}, got {}",
                                 (dir / "sweep.json").string(), shard.dump()));
  return Shard{shard["index"].get<int>(), shard["count"].get<int>()};
}

std::string stamp_kind(const nlohmann::json& stamp) {
  const auto kind = stamp.value("kind", nlohmann::json("sweep"));
  return kind.is_string() ? kind.get<std::string>() : kind.dump();
}

void stamp_or_check(const fs::path& dir, const nlohmann::json& config_document,
                    const std::optional<ShardStamp>& stamp) {
  const std::optional<Shard> shard =
      stamp ? std::optional<Shard>(stamp->shard) : std::optional<Shard>();
  const auto path = dir / "sweep.json";
  if (!fs::exists(path)) {
    // Without the stamp, nothing says which configuration and seed the rows
    // come from: a resume under another seed would mix two runs.
    if (fs::exists(dir / "trials.csv"))
      throw InputError(fmt::format(
          "{}: missing, but {} exists: the configuration and seed of its rows are unknown, so "
          "the directory cannot be continued; use a new --out directory",
          path.string(), (dir / "trials.csv").string()));
    return write_file_atomically(path, sweep_stamp(config_document, stamp).dump(2) + "\n");
  }
  const nlohmann::json previous = read_stamp(dir);
  if (previous.value("config", nlohmann::json()) != config_document)
    throw InputError(
        fmt::format("{}: this directory holds a different sweep configuration; "
                    "use a new --out directory",
                    path.string()));
  const auto previous_shard = stamp_shard(previous, dir);
  if (previous_shard != shard) {
    const auto name = [](const std::optional<Shard>& s) {
      return s ? "shard " + to_string(*s) : std::string("the whole sweep");
    };
    throw InputError(
        fmt::format("{}: this directory holds {} of this configuration, not {}; "
                    "use a new --out directory",
                    path.string(), name(previous_shard), name(shard)));
  }
}

}  // namespace ilgap
