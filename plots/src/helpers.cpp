#include <fmt/format.h>

#include "figures.hpp"

namespace ilgap::plots {

std::string format_number(double value) { return fmt::format("{:.3g}", value); }

double log_safe_lower(double mean, double lower, bool& clipped) {
  if (lower > 0) return lower;
  clipped = true;
  return mean / 10.0;
}

std::pair<int, int> panel_layout(int panels) {
  if (panels <= 1) return {1, 1};
  if (panels == 2) return {1, 2};
  if (panels <= 4) return {2, 2};
  if (panels <= 6) return {2, 3};
  return {(panels + 2) / 3, 3};
}

}  // namespace ilgap::plots
