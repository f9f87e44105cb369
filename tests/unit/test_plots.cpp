// `ilgap plot` end to end on a tiny results directory (`ilgap sweep quick`):
// every expected figure is a PNG of the expected size with its caption, and a
// malformed results file or a missing gnuplot exits with code 2, one line
// naming the problem, and no image.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <optional>

#include <catch2/catch.hpp>

#include "../support/run.hpp"

using Catch::Matchers::Contains;
using namespace ilgap::test;
namespace fs = std::filesystem;

namespace {

struct PngSize {
  bool valid = false;
  std::uint32_t width = 0, height = 0;
};

// The 8-byte signature, then the IHDR chunk: length 13, "IHDR", width, height (big endian).
PngSize read_png_size(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 24> head{};
  if (!in.read(reinterpret_cast<char*>(head.data()), head.size())) return {};
  static constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P',  'N',  'G',
                                                              '\r', '\n', 0x1a, '\n'};
  if (!std::equal(kSignature.begin(), kSignature.end(), head.begin())) return {};
  if (std::string(head.begin() + 12, head.begin() + 16) != "IHDR") return {};
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t{head[at]} << 24) | (std::uint32_t{head[at + 1]} << 16) |
           (std::uint32_t{head[at + 2]} << 8) | std::uint32_t{head[at + 3]};
  };
  return {true, be32(16), be32(20)};
}

std::size_t count_images(const fs::path& dir) {
  std::size_t n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") ++n;
  return n;
}

// One environment variable set for the scope of a test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) previous_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (previous_)
      ::setenv(name_, previous_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> previous_;
};

// A fresh `quick` sweep in dir/results.
fs::path quick_results(const TempDir& dir) {
  const auto results = dir / "results";
  REQUIRE(run_ilgap("sweep quick --quiet --threads 2 --out " + quoted(results)).exit_code == 0);
  return results;
}

}  // namespace

TEST_CASE("ilgap plot writes every figure of a quick sweep as a PNG with its caption", "[plots]") {
  TempDir dir("plots");
  const auto results = quick_results(dir);
  const auto figures = dir / "figures";
  const auto run = run_ilgap("plot " + quoted(results) + " --out " + quoted(figures));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);

  // The figures the quick preset must give (mm-lower-bound S=2, bc-lower-bound
  // S=6, mixture S=8; BC has no estimation error; the mixture has one H).
  const std::vector<std::string> expected = {"rate-mm-lower-bound-S2-mm-gap-vs-n",
                                             "rate-mm-lower-bound-S2-mm-gap-vs-h",
                                             "rate-bc-lower-bound-S6-bc-gap-vs-n",
                                             "rate-bc-lower-bound-S6-bc-gap-vs-h",
                                             "rate-bc-lower-bound-S6-re-estimation-error-vs-n",
                                             "rate-bc-lower-bound-S6-re-estimation-error-vs-h",
                                             "rate-mixture-S8-re-gap-vs-n",
                                             "constant-mm-lower-bound-S2-mm-gap",
                                             "constant-bc-lower-bound-S6-bc-gap",
                                             "constant-bc-lower-bound-S6-re-estimation-error",
                                             "samp-mixture-S8-H20",
                                             "estimation-error-bc-lower-bound-S6",
                                             "estimation-error-mixture-S8",
                                             "lemma7",
                                             "missing-mass"};
  for (const auto& name : expected) {
    INFO(name);
    const auto png = figures / (name + ".png");
    REQUIRE(fs::exists(png));
    CHECK(fs::file_size(png) > 2000);
    const PngSize size = read_png_size(png);
    CHECK(size.valid);
    CHECK(size.width == 800);
    CHECK(size.height == 560);
    const std::string caption = slurp(figures / (name + ".txt"));
    CHECK_THAT(caption, Contains("Command: ilgap plot"));
    if (name == "lemma7" || name == "missing-mass") {
      CHECK_THAT(caption, Contains("fixed seed"));
    } else {
      CHECK_THAT(caption, Contains("sweep `quick`"));
      CHECK_THAT(caption, Contains("seed 7"));
    }
  }
  // Nothing else is claimed: every PNG is listed on stdout and in index.txt,
  // there are no leftover temporary files, and no figure is drawn twice.
  const std::string index = slurp(figures / "index.txt");
  std::size_t listed = 0;
  for (const auto& e : fs::directory_iterator(figures)) {
    const auto file = e.path().filename().string();
    CHECK(file.front() != '.');
    if (e.path().extension() == ".png") {
      ++listed;
      CHECK_THAT(run.out, Contains(file));
      CHECK_THAT(index, Contains(file));
      CHECK(fs::exists(figures / (e.path().stem().string() + ".txt")));
    }
  }
  CHECK(listed == static_cast<std::size_t>(std::count(run.out.begin(), run.out.end(), '\n')));
  // mm-lower-bound's RE gap is 0 in every cell: not drawn, and the reason is recorded.
  CHECK_FALSE(fs::exists(figures / "rate-mm-lower-bound-S2-re-gap-vs-n.png"));
  CHECK_THAT(index, Contains("rate-mm-lower-bound-S2-re-gap-vs-n: the metric is 0 in every cell"));
}

TEST_CASE("ilgap plot without a results directory draws the theory figures, --format svg",
          "[plots]") {
  TempDir dir("plots-theory");
  const auto run = run_ilgap("plot --out " + quoted(dir / "f") + " --format svg");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  for (const char* name : {"lemma7", "missing-mass"}) {
    const std::string svg = slurp(dir / "f" / (std::string(name) + ".svg"));
    CHECK_THAT(svg, Contains("<svg"));
    CHECK_THAT(svg, Contains("</svg>"));
  }
  CHECK(count_images(dir / "f") == 0);
}

TEST_CASE(
    "ilgap plot rejects bad results and a missing gnuplot with exit code 2, a failing one with 4",
    "[plots]") {
  TempDir dir("plots-bad");
  const auto results = quick_results(dir);
  const auto figures = dir / "figures";
  auto expect_error = [&](const std::string& arguments, const std::string& expected, int code = 2) {
    const auto run = run_ilgap(arguments);
    INFO(arguments << "\n" << run.err);
    CHECK(run.exit_code == code);
    CHECK_THAT(run.err, Contains(expected));
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    CHECK(count_images(figures) == 0);
  };
  const std::string plot = "plot " + quoted(results) + " --out " + quoted(figures);

  SECTION("gnuplot not in PATH") {
    TempDir empty("plots-empty-path");
    ScopedEnv path("PATH", empty.path().string());
    expect_error(plot, "gnuplot not found");
  }
  SECTION("ILGAP_GNUPLOT names a missing binary") {
    ScopedEnv gnuplot("ILGAP_GNUPLOT", (dir / "no-gnuplot").string());
    expect_error(plot, "no-gnuplot");
  }
  SECTION("ILGAP_GNUPLOT names a program that fails: no image is left behind") {
    ScopedEnv gnuplot("ILGAP_GNUPLOT", "false");
    expect_error(plot, "gnuplot (", 4);  // the system failed, not the input
  }
  SECTION("missing directory") {
    expect_error("plot " + quoted(dir / "nowhere") + " --out " + quoted(figures), "nowhere");
  }
  SECTION("missing summary.json") {
    fs::remove(results / "summary.json");
    expect_error(plot, "summary.json");
  }
  SECTION("malformed summary.json") {
    std::ofstream(results / "summary.json") << "{ \"config\": ";
    expect_error(plot, "summary.json");
  }
  SECTION("summary.json without fits") {
    std::ofstream(results / "summary.json") << R"({"config": {"name": "quick"}, "rows": 1})";
    expect_error(plot, "summary.json: missing field fits");
  }
  SECTION("malformed trials.csv") {
    std::ofstream(results / "trials.csv", std::ios::app) << "mixture,8,2,20,10,not-a-number\n";
    expect_error(plot, "trials.csv");
  }
  SECTION("trials.csv that summary.json does not describe") {
    const std::string text = slurp(results / "trials.csv");
    std::ofstream(results / "trials.csv") << text.substr(0, text.rfind('\n', text.size() - 2) + 1);
    expect_error(plot, "stale summary");
  }
}
