// The shared machinery of the sweeps (sweep_runner.hpp): directory, stamp,
// append-only files and cutting them back to complete trials.
#include "ilgap/sweep_runner.hpp"

#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

namespace ilgap {

namespace fs = std::filesystem;

void open_sweep_directory(const fs::path& dir, bool resume) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw InputError(fmt::format("{}: cannot create the output directory: {}", dir.string(),
                                 error.message()));
  const auto trials_path = dir / "trials.csv";
  if (fs::exists(trials_path) && !resume)
    throw InputError(fmt::format("{}: exists; pass --resume to continue it, or choose another --out",
                                 trials_path.string()));
}

nlohmann::json sweep_stamp(const nlohmann::json& config_document, const std::optional<Shard>& shard) {
  nlohmann::json stamp = {{"ilgap_version", ILGAP_VERSION}, {"config", config_document}};
  if (shard) stamp["shard"] = {{"index", shard->index}, {"count", shard->count}};
  return stamp;
}

nlohmann::json read_stamp(const fs::path& dir) {
  const auto path = dir / "sweep.json";
  if (!fs::exists(path))
    throw InputError(fmt::format("{}: missing; not a sweep directory", path.string()));
  try {
    return nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: malformed JSON: {}", path.string(), e.what()));
  }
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

void stamp_or_check(const fs::path& dir, const nlohmann::json& config_document,
                    const std::optional<Shard>& shard) {
  const auto path = dir / "sweep.json";
  if (!fs::exists(path))
    return write_file_atomically(path, sweep_stamp(config_document, shard).dump(2) + "\n");
  const nlohmann::json previous = read_stamp(dir);
  if (previous.value("config", nlohmann::json()) != config_document)
    throw InputError(fmt::format("{}: this directory holds a different sweep configuration; "
                                 "use a new --out directory",
                                 path.string()));
  const auto previous_shard = stamp_shard(previous, dir);
  if (previous_shard != shard) {
    const auto name = [](const std::optional<Shard>& s) {
      return s ? "shard " + to_string(*s) : std::string("the whole sweep");
    };
    throw InputError(fmt::format("{}: this directory holds {} of this configuration, not {}; "
                                 "use a new --out directory",
                                 path.string(), name(previous_shard), name(shard)));
  }
}

void keep_file_prefix(const fs::path& path, std::size_t bytes, bool torn_header,
                      const std::string& header) {
  if (torn_header) return write_file_atomically(path, header + "\n");
  fs::resize_file(path, bytes);
}

void keep_rows(const fs::path& path, std::size_t rows, const std::string& header) {
  if (!fs::exists(path)) return write_file_atomically(path, header + "\n");
  const std::string text = read_text_file(path);
  std::size_t offset = 0;
  for (std::size_t line = 0; line <= rows; ++line) {
    const auto newline = text.find('\n', offset);
    if (newline == std::string::npos) return write_file_atomically(path, header + "\n");
    offset = newline + 1;
  }
  fs::resize_file(path, offset);
}

AppendFile::AppendFile(fs::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    throw InputError(fmt::format("{}: cannot open for appending: {}", path_.string(),
                                 std::strerror(errno)));
}

AppendFile::~AppendFile() { ::close(fd_); }

void AppendFile::append(std::string_view text) {
  while (!text.empty()) {
    const auto written = ::write(fd_, text.data(), text.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0)
      throw InputError(fmt::format("{}: write failed: {} (the file keeps the trials written "
                                   "before; --resume continues it)",
                                   path_.string(), std::strerror(errno)));
    text.remove_prefix(static_cast<std::size_t>(written));
  }
}

void AppendFile::sync() {
  if (::fsync(fd_) != 0)
    throw InputError(fmt::format("{}: fsync failed: {}", path_.string(), std::strerror(errno)));
}

double thread_cpu_seconds() {
  timespec now{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

PeriodicSync::PeriodicSync(std::vector<AppendFile*> files,
                           std::chrono::steady_clock::duration interval)
    : files_(std::move(files)), interval_(interval), last_(std::chrono::steady_clock::now()) {}

void PeriodicSync::sync_if_due() {
  if (std::chrono::steady_clock::now() - last_ >= interval_) sync();
}

void PeriodicSync::sync() {
  for (auto* file : files_) file->sync();
  last_ = std::chrono::steady_clock::now();
}

}  // namespace ilgap
