#include "style.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap::style {

std::string terminal(ImageFormat format) {
  const std::string font = fmt::format("font '{},{}'", kFont, kFontSize);
  switch (format) {
    case ImageFormat::png:
      return fmt::format("set terminal pngcairo size {},{} enhanced {} linewidth 1.2", kFigureWidth,
                         kFigureHeight, font);
    case ImageFormat::svg:
      return fmt::format(
          "set terminal svg size {},{} enhanced {} linewidth 1.2 background '#ffffff'",
          kFigureWidth, kFigureHeight, font);
    case ImageFormat::pdf:
      return fmt::format("set terminal pdfcairo size {:.3f}in,{:.3f}in enhanced {} linewidth 1.2",
                         kFigureWidth / 96.0, kFigureHeight / 96.0, font);
  }
  return "";
}

std::string estimator_colour(Algorithm estimator) {
  switch (estimator) {
    case Algorithm::bc:
      return "#0072B2";
    case Algorithm::mm:
      return "#D55E00";
    case Algorithm::re:
      return "#009E73";
    case Algorithm::re_exp:
      return "#56B4E9";
    case Algorithm::re_rnd:
      return "#CC79A7";
    case Algorithm::re_var:
      return "#E69F00";
    case Algorithm::re_max:
      return "#000000";
    case Algorithm::select:
      return "#999999";
  }
  return "#000000";
}

std::string estimator_label(Algorithm estimator) {
  switch (estimator) {
    case Algorithm::bc:
      return "BC";
    case Algorithm::mm:
      return "MM";
    case Algorithm::re:
      return "RE";
    case Algorithm::re_exp:
      return "RE-EXP";
    case Algorithm::re_rnd:
      return "RE-RND";
    case Algorithm::re_var:
      return "RE-VAR";
    case Algorithm::re_max:
      return "RE-MAX";
    case Algorithm::select:
      return "BC or MM (held out)";
  }
  return "?";
}

std::string shade(const std::string& colour, int index, int count) {
  if (count <= 1 || colour.size() != 7) return colour;
  // From 45% towards white (index 0) to 35% towards black (index count-1).
  const double t = static_cast<double>(index) / (count - 1);
  const double toward_white = std::max(0.0, 0.45 * (1.0 - 2.0 * t));
  const double toward_black = std::max(0.0, 0.35 * (2.0 * t - 1.0));
  std::string out = "#";
  for (int c = 0; c < 3; ++c) {
    const double v = std::stoi(colour.substr(1 + 2 * static_cast<std::size_t>(c), 2), nullptr, 16);
    const double mixed = v + (255.0 - v) * toward_white - v * toward_black;
    out += fmt::format("{:02x}", static_cast<int>(std::lround(std::clamp(mixed, 0.0, 255.0))));
  }
  return out;
}

int point_type(int index) {
  static constexpr int kTypes[] = {7, 5, 9, 13, 11, 15};
  return kTypes[static_cast<std::size_t>(index) % std::size(kTypes)];
}

std::string metric_axis_label(const std::string& metric) {
  if (metric == "gap") return "imitation gap J(π^E) − J(π̂)";
  if (metric == "worst_case_gap") return "worst-case gap Σ_t TV(d^E_t, d_t^{π̂})";
  if (metric == "estimation_error") return "estimation error Σ_t TV(d^E_t, target_t)";
  throw InputError("unknown metric '" + metric + "'");
}

std::string metric_short(const std::string& metric) {
  if (metric == "gap") return "gap";
  if (metric == "worst_case_gap") return "worst-case gap";
  if (metric == "estimation_error") return "estimation error";
  throw InputError("unknown metric '" + metric + "'");
}

std::string rate_text(Rate rate) {
  switch (rate) {
    case Rate::bc:
      return "H^2/N";
    case Rate::mm:
      return "H/√N";
    case Rate::re:
    case Rate::re_estimation:
      return "H^{3/2}/N";
  }
  return "?";
}

std::string rate_text_with_states(Rate rate) {
  switch (rate) {
    case Rate::bc:
      return "min(H, S H^2/N)";
    case Rate::mm:
      return "min(H, H√(S/N))";
    case Rate::re:
      return "min(H, S H^{3/2}/N, H√(S/N))";
    case Rate::re_estimation:
      return "S H^{3/2}/N";
  }
  return "?";
}

std::string quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace ilgap::style
