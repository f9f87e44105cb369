#pragma once
// A walker trial's finished games, kept on disk until the trial's row is in
// trials.csv, so that an interrupted trial resumes at its next game instead
// of its first (a SAC game is about 40 CPU minutes). One file per game,
// DIR/games/<env>-<variant>-n<N>-seed<s>/<game>.json (docs/formats.md), written
// atomically; the grid removes a trial's folder once its row is written.

#include <filesystem>
#include <string>
#include <vector>

#include "ilgap/walker_experiment.hpp"

namespace ilgap {

class WalkerGameCheckpoints {
 public:
  // The folder of one trial under `out`, and its games' names in the
  // experiment's order.
  WalkerGameCheckpoints(const std::filesystem::path& out, const std::string& env,
                        const std::string& variant, int n, int seed,
                        std::vector<std::string> games);
  // load: a kept game's outcome exactly as it was played (InputError naming
  // the file if it is not one); save: keeps a game, unless a value is not
  // finite (JSON has no NaN: that game is played again on resume).
  WalkerGameStore store() const;
  void remove() const;  // the trial's row is written: its games are no longer needed

 private:
  std::filesystem::path file(std::size_t game) const;
  std::filesystem::path dir_;
  std::string key_;
  std::vector<std::string> games_;
};

// DIR/games, the parent of every trial's folder.
std::filesystem::path walker_checkpoints_root(const std::filesystem::path& out);

}  // namespace ilgap
