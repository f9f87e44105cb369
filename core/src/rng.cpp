#include "ilgap/rng.hpp"

#include <array>

namespace ilgap {

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t mix_seed(std::uint64_t base, std::span<const std::uint64_t> words) {
  std::uint64_t h = splitmix64(base);
  for (const auto word : words) h = splitmix64(h ^ word);
  return h;
}

std::uint64_t trial_seed(std::uint64_t base, std::string_view instance, int n, int horizon,
                         int trial) {
  const std::array<std::uint64_t, 4> words{fnv1a(instance), static_cast<std::uint64_t>(n),
                                           static_cast<std::uint64_t>(horizon),
                                           static_cast<std::uint64_t>(trial)};
  return mix_seed(base, words);
}

}  // namespace ilgap
