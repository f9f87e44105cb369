#pragma once
// Reproducible random streams. Every trial draws from its own std::mt19937_64
// seeded by trial_seed, so results do not depend on thread count or order.

#include <cstdint>
#include <random>
#include <span>
#include <string_view>

namespace ilgap {

using Rng = std::mt19937_64;

// 64-bit FNV-1a of a string (instance identifiers).
std::uint64_t fnv1a(std::string_view text);
// SplitMix64 finaliser: a bijective mixer of 64-bit words.
std::uint64_t splitmix64(std::uint64_t x);
// Folds the words in order: h = splitmix64(h ^ word) starting from the base seed.
std::uint64_t mix_seed(std::uint64_t base, std::span<const std::uint64_t> words);
// Seed of one trial's stream: mix_seed(base, {fnv1a(instance), N, H, trial}).
std::uint64_t trial_seed(std::uint64_t base, std::string_view instance, int n, int horizon,
                         int trial);

// Uniform double in [0, 1) from the top 53 bits of one draw (portable, unlike
// std::uniform_real_distribution). Inline: samplers call it once per step.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace ilgap
