// The games' learning-curve figure (plots/src/curve_figures.cpp) on a
// hand-written curves.csv whose seeds take different steps per round, and
// the step axis's ticks in the gnuplot script that draws it.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "../../plots/src/figures.hpp"
#include "../support/run.hpp"
#include "ilgap/figure.hpp"
#include "ilgap/plots.hpp"

using namespace ilgap::test;

TEST_CASE("learning curves put seeds with different steps per round on one step axis", "[plots]") {
  TempDir dir("curve-figure");
  const auto path = dir / "curves.csv";
  // Seed 0 reaches 0, 10, 20 steps; seed 1 reaches 0, 15, 30.
  std::ofstream(path) << "n,seed,estimator,round,env_steps,ipm,true_return\n"
                         "4,0,mm,0,0,1.0,5\n4,0,mm,1,10,0.8,6\n4,0,mm,2,20,0.6,7\n"
                         "4,1,mm,0,0,0.9,5\n4,1,mm,1,15,0.5,8\n4,1,mm,2,30,0.4,9\n";
  const ilgap::Figure f =
      ilgap::plots::learning_curves_figure(path, 4, std::nullopt, "curves", "test");
  REQUIRE(f.panels.size() == 2);
  const auto& series = f.panels[0].series;
  REQUIRE(series.size() == 2);  // MM's band and its mean
  const auto& band = series[0].points;
  // Every step count a seed reached, up to the smaller final count (20): at
  // each, a seed's value is its latest round's at or before it.
  REQUIRE(band.size() == 4);
  const double x[] = {0, 10, 15, 20}, mean[] = {0.95, 0.85, 0.65, 0.55},
               lowest[] = {0.9, 0.8, 0.5, 0.5}, highest[] = {1.0, 0.9, 0.8, 0.6};
  for (std::size_t k = 0; k < band.size(); ++k) {
    INFO("point " << k);
    CHECK(band[k].x == x[k]);
    CHECK(band[k].y == Approx(mean[k]).epsilon(1e-12));
    CHECK(band[k].lower == Approx(lowest[k]).epsilon(1e-12));
    CHECK(band[k].upper == Approx(highest[k]).epsilon(1e-12));
    CHECK(series[1].points[k].y == band[k].y);
  }
  // The return panel takes the same steps.
  CHECK(f.panels[1].series[1].points[2].y == Approx(7.0));  // (6 + 8) / 2
}

TEST_CASE("a step axis of hundreds of thousands has a few ticks labelled 100k, not 100000",
          "[plots]") {
  TempDir dir("curve-ticks");
  const auto path = dir / "curves.csv";
  std::ofstream(path) << "n,seed,estimator,round,env_steps,ipm,true_return\n"
                         "4,0,mm,0,0,1.0,5\n4,0,mm,1,200000,0.8,6\n4,0,mm,2,405000,0.6,7\n";
  const ilgap::Figure f =
      ilgap::plots::learning_curves_figure(path, 4, std::nullopt, "curves", "test");
  // gnuplot behind a wrapper that keeps the script it reads.
  const auto script = dir / "figure.gp", gnuplot = dir / "gnuplot";
  std::ofstream(gnuplot) << "#!/bin/sh\ntee " << quoted(script) << " | exec gnuplot \"$@\"\n";
  std::filesystem::permissions(gnuplot, std::filesystem::perms::owner_all);
  ilgap::render_figure(f, dir.path(), ilgap::ImageFormat::png, gnuplot, "test");
  const std::string text = slurp(script);
  // The range is padded by 5% either side: [-20250, 425250], so a step of 100k.
  const std::string ticks =
      R"(set xtics ("0" 0, "100k" 100000, "200k" 200000, "300k" 300000, "400k" 400000))";
  CHECK(text.find(ticks) != std::string::npos);
  CHECK(text.find("set xtics autofreq") != std::string::npos);  // reset before each panel
}
