#include "ilgap/walker_checkpoints.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include <nlohmann/json.hpp>

#include "ilgap/io.hpp"
#include "ilgap/json_fields.hpp"

namespace ilgap {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kFormat = "ilgap-walker-game-1";

bool finite(const WalkerGameOutcome& o) {
  bool ok = std::isfinite(o.game_return) && std::isfinite(o.moment_distance) &&
            std::isfinite(o.start_moment_distance) && std::isfinite(o.average_return) &&
            std::isfinite(o.average_moment_distance) && std::isfinite(o.oracle.mu) &&
            std::isfinite(o.oracle.beta);
  for (const walkers::GameRound& r : o.curve)
    ok = ok && std::isfinite(r.moment_distance) && std::isfinite(r.true_return) &&
         std::isfinite(r.discriminator_norm);
  return ok;
}

// nlohmann writes a double with the fewest digits that read back to the
// same double, so a kept game reproduces trials.csv's bytes.
json to_json(const std::string& key, const std::string& game, const WalkerGameOutcome& o) {
  json curve = json::array();
  for (const walkers::GameRound& r : o.curve)
    curve.push_back({r.round, r.env_steps, r.moment_distance, r.true_return, r.discriminator_norm});
  return {{"format", kFormat},
          {"trial", key},
          {"game", game},
          {"return", o.game_return},
          {"ipm", o.moment_distance},
          {"start_ipm", o.start_moment_distance},
          {"avg_return", o.average_return},
          {"avg_ipm", o.average_moment_distance},
          {"mu", o.oracle.mu},
          {"beta", o.oracle.beta},
          {"curve", curve}};
}

WalkerGameOutcome from_json(const json& j, const JsonLocation& where, const std::string& key,
                            const std::string& game) {
  json_object(j, where);
  json_reject_unknown(j,
                      {"format", "trial", "game", "return", "ipm", "start_ipm", "avg_return",
                       "avg_ipm", "mu", "beta", "curve"},
                      where);
  const auto text = [&](const char* name, const std::string& expected) {
    const std::string got = json_string(json_required(j, name, where), where.member(name));
    if (got != expected)
      where.member(name).fail(fmt::format("is \"{}\", expected \"{}\"", got, expected));
  };
  text("format", kFormat);
  text("trial", key);
  text("game", game);
  const auto number = [&](const char* name) {
    return json_number(json_required(j, name, where), where.member(name));
  };
  WalkerGameOutcome o;
  o.game_return = number("return");
  o.moment_distance = number("ipm");
  o.start_moment_distance = number("start_ipm");
  o.average_return = number("avg_return");
  o.average_moment_distance = number("avg_ipm");
  o.oracle = {number("mu"), number("beta")};
  const JsonLocation at = where.member("curve");
  const json& curve = json_array(json_required(j, "curve", where), at, "the game's rounds");
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const json& r = json_array(curve[i], at[i], "[round, env_steps, ipm, return, norm]");
    if (r.size() != 5) at[i].fail(fmt::format("has {} values, expected 5", r.size()));
    const double steps = json_number(r[1], at[i][1]);
    if (steps < 0 || steps != std::floor(steps)) at[i][1].fail("expected a step count");
    o.curve.push_back({json_int(r[0], at[i][0]), static_cast<long long>(steps),
                       json_number(r[2], at[i][2]), json_number(r[3], at[i][3]),
                       json_number(r[4], at[i][4])});
  }
  if (o.curve.empty()) at.fail("has no rounds");
  return o;
}

}  // namespace

fs::path walker_checkpoints_root(const fs::path& out) { return out / "games"; }

WalkerGameCheckpoints::WalkerGameCheckpoints(const fs::path& out, const std::string& env,
                                             const std::string& variant, int n, int seed,
                                             std::vector<std::string> games)
    : key_(fmt::format("{}-{}-n{}-seed{}", env, variant, n, seed)), games_(std::move(games)) {
  dir_ = walker_checkpoints_root(out) / key_;
}

fs::path WalkerGameCheckpoints::file(std::size_t game) const {
  return dir_ / (games_.at(game) + ".json");
}

WalkerGameStore WalkerGameCheckpoints::store() const {
  // Each function holds its own copy: the store may outlive this object.
  return {[self = *this](std::size_t g) -> std::optional<WalkerGameOutcome> {
            const fs::path path = self.file(g);
            if (!fs::exists(path)) return std::nullopt;
            return from_json(read_json_file(path), {path.string(), ""}, self.key_,
                             self.games_[g]);
          },
          [self = *this](std::size_t g, const WalkerGameOutcome& o) {
            if (!finite(o)) return;
            fs::create_directories(self.dir_);
            write_file_atomically(self.file(g),
                                  to_json(self.key_, self.games_[g], o).dump() + "\n");
          }};
}

void WalkerGameCheckpoints::remove() const { fs::remove_all(dir_); }

}  // namespace ilgap
