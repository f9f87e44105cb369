// A run's output directory and its stamp (results_directory.hpp).
#include "ilgap/results_directory.hpp"

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

namespace ilgap {

namespace fs = std::filesystem;

void open_sweep_directory(const fs::path& dir, bool resume) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", dir.string(), error.message()));
  const auto trials_path = dir / "trials.csv";
  if (fs::exists(trials_path) && !resume)
    throw InputError(fmt::format(
        "{}: exists; pass --resume to continue it, or choose another --out", trials_path.string()));
}

nlohmann::json sweep_stamp(const nlohmann::json& config_document,
                           const std::optional<Shard>& shard) {
  nlohmann::json stamp = {{"ilgap_version", ILGAP_VERSION}, {"config", config_document}};
  if (shard) stamp["shard"] = {{"index", shard->index}, {"count", shard->count}};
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

void stamp_or_check(const fs::path& dir, const nlohmann::json& config_document,
                    const std::optional<Shard>& shard) {
  const auto path = dir / "sweep.json";
  if (!fs::exists(path))
    return write_file_atomically(path, sweep_stamp(config_document, shard).dump(2) + "\n");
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
