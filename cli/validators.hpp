#pragma once
// Numeric checks for command-line options. CLI11 2.1's PositiveNumber and
// NonNegativeNumber report their range up to DBL_MAX in 300 digits; these say
// what is wrong with the value in a few words.

#include <string>

#include <CLI/CLI.hpp>

namespace ilgap::cli {

namespace detail {

// Rejects values that do not parse as numbers or fail `accept`, as
// "<value> <requirement>".
template <typename Accept>
CLI::Validator number_check(Accept accept, const std::string& requirement,
                            const std::string& name) {
  return CLI::Validator(
      [accept, requirement](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        return accept(value) ? std::string() : text + " " + requirement;
      },
      name);
}

}  // namespace detail

inline const CLI::Validator positive =
    detail::number_check([](double v) { return v > 0.0; }, "must be positive", "POSITIVE");
inline const CLI::Validator non_negative =
    detail::number_check([](double v) { return v >= 0.0; }, "must be non-negative", "NON-NEGATIVE");

}  // namespace ilgap::cli
