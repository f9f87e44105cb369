#pragma once
// The named random streams of the walker code. A stream's seed mixes a base
// seed with its tag and the indices that tell its draws apart (a seed, N, a
// round); the tags are fixed, since every result depends on them.

#include <array>
#include <cstdint>

#include "ilgap/rng.hpp"

namespace ilgap::walkers {

enum class Stream : std::uint64_t {
  episode = 0x77616c6b6572,  // "walker": episode i of a rollout batch
  demos = 0xde305,           // the expert's demonstrations D
  bc = 0xbc,                 // BC on all of D; the ensemble of `walker replay`
  bc_member = 0x6263,        // "bc": member i of a BC ensemble
  ensemble = 0xe25,          // the BC ensemble on D1 (the experiments)
  rnd = 0x2d,                // the RND regressor of M_RND
  replay = 0x4e9,            // BC's rollouts in the replay estimate
  truth = 0x7a7,             // expert episodes for J(pi^E)
  eval = 0xe7a1,             // evaluation episodes of a learned policy
  game = 0x9a3e,             // one moment game of a trial
  game_features = 0x9f,      // the game's discriminator features
  game_ars = 0xa25,          // the policy player's ARS in one round
  game_rollouts = 0x2011,    // the game's measurement rollouts
  game_mlp = 0x9d15,         // the MLP discriminator's weights and, per round, minibatches
  game_sac = 0x5ac,          // the SAC policy player (its networks, exploration, batches)
  ars = 0x617273,            // "ars": one ARS iteration's directions
  ars_eval = 0x6576616c,     // "eval": one ARS evaluation
  bootstrap = 0xb007,        // a BC member's bootstrap resample (xor with its seed)
  exponent_fit = 0xf17,      // the bootstrap of the exponent fits (xor with the base seed)
  code_ensemble = 0xc0de25,  // the code target's BC ensemble on its D1
  code_rnd = 0xc0de2d,       // the code target's RND regressor
  code_replay = 0xc0de4e9,   // the code target's BC rollouts
};

// mix_seed(seed, {tag, indices...}).
template <typename... Indices>
std::uint64_t stream_seed(std::uint64_t seed, Stream tag, Indices... indices) {
  const std::array<std::uint64_t, 1 + sizeof...(Indices)> words{
      static_cast<std::uint64_t>(tag), static_cast<std::uint64_t>(indices)...};
  return mix_seed(seed, words);
}

// seed ^ tag: the streams that were derived by xor.
inline std::uint64_t xor_stream(std::uint64_t seed, Stream tag) {
  return seed ^ static_cast<std::uint64_t>(tag);
}

}  // namespace ilgap::walkers
