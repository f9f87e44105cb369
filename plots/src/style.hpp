#pragma once
// The one visual style of every figure: fonts, terminals, one colour per
// estimator (BC, MM, RE) everywhere, and the axis labels.

#include <string>

#include "ilgap/estimators.hpp"
#include "ilgap/plots.hpp"
#include "ilgap/rates.hpp"

namespace ilgap::style {

inline constexpr const char* kFont = "DejaVu Sans";
inline constexpr int kFontSize = 11;
inline constexpr const char* kReferenceColour = "#000000";  // theory slopes
inline constexpr const char* kFitColour = "#555555";
inline constexpr const char* kSaturatedColour = "#999999";
inline constexpr const char* kExactColour = "#000000";  // exact curves (theory figures)

// `set terminal ...` for the format at kFigureWidth × kFigureHeight.
std::string terminal(ImageFormat format);
// Okabe–Ito colours: BC blue, MM vermillion, RE bluish green.
std::string estimator_colour(Algorithm estimator);
std::string estimator_label(Algorithm estimator);  // "BC", "MM", "RE"
// The estimator's colour, lighter for small index, darker for large, so that
// lines for H (or N) = index among `count` keep the estimator's hue.
std::string shade(const std::string& colour, int index, int count);
// Filled circle, square, triangle, diamond, ... for index 0, 1, 2, ...
int point_type(int index);

// Metric names as in trials.csv, and their axis labels with math.
std::string metric_axis_label(const std::string& metric);
std::string metric_short(const std::string& metric);  // "gap", "worst-case gap", ...
// "H^2/N", "H/√N", "H^{3/2}/N" (enhanced text), and with S: "S H^2/N", ...
std::string rate_text(Rate rate);
std::string rate_text_with_states(Rate rate);

// Escapes a string for a double-quoted gnuplot string (enhanced text kept).
std::string quote(const std::string& text);

}  // namespace ilgap::style
