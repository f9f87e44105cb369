#pragma once
// Numeric checks for command-line options, each naming the valid range in its
// refusal (docs/errors.md, "Option ranges"). CLI11 2.1's PositiveNumber and
// NonNegativeNumber report their range up to DBL_MAX in 300 digits, and its
// integer conversion wraps "-1" into an unsigned seed; these say what is wrong
// with the value in a few words.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

namespace ilgap::cli {

namespace detail {

// Rejects values that do not parse as finite numbers or fail `accept`, as
// "<value> <requirement>".
template <typename Accept>
CLI::Validator number_check(Accept accept, const std::string& requirement,
                            const std::string& name) {
  return CLI::Validator(
      [accept, requirement](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value))
          return "'" + text + "' is not a finite number";
        return accept(value) ? std::string() : text + " " + requirement;
      },
      name);
}

}  // namespace detail

inline const CLI::Validator positive =
    detail::number_check([](double v) { return v > 0.0; }, "must be positive", "POSITIVE");
inline const CLI::Validator non_negative =
    detail::number_check([](double v) { return v >= 0.0; }, "must be non-negative", "NON-NEGATIVE");

// A finite number in (0, 1) (split fractions, failure probabilities).
inline const CLI::Validator fraction = detail::number_check(
    [](double v) { return v > 0.0 && v < 1.0; }, "is not in (0, 1)", "in (0, 1)");
// Any finite number (NaN and infinity refused).
inline const CLI::Validator finite =
    detail::number_check([](double) { return true; }, "", "FINITE");

// A count or size written as a decimal integer in [minimum, maximum]; the
// option may be stored as a double (the bounds commands), so 1.5, 1e3 and inf
// are refused here rather than computed with.
inline CLI::Validator integer_in(std::int64_t minimum, std::int64_t maximum) {
  return CLI::Validator(
      [minimum, maximum](std::string& text) -> std::string {
        std::int64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size() || value < minimum ||
            value > maximum)
          return fmt::format("'{}' is not an integer in [{}, {}]", text, minimum, maximum);
        return {};
      },
      fmt::format("INT in [{}, {}]", minimum, maximum));
}
inline const CLI::Validator positive_integer =
    integer_in(1, std::int64_t{1} << 53);  // exact as a double

// A seed: a decimal integer in [0, 2^64 - 1], refused rather than wrapped or
// saturated outside it.
inline const CLI::Validator seed = CLI::Validator(
    [](std::string& text) -> std::string {
      std::uint64_t value = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (error != std::errc() || end != text.data() + text.size())
        return fmt::format("'{}' is not a seed, an integer in [0, {}]", text,
                           std::numeric_limits<std::uint64_t>::max());
      return {};
    },
    "SEED in [0, 2^64-1]");

// Worker threads: [1, 1024]; every thread holds a trial's work tables.
inline const CLI::Validator thread_count = integer_in(1, 1024);

}  // namespace ilgap::cli
