#pragma once
// Sweep directories as an interrupted run leaves them, for the resume tests.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ilgap::test {

// Byte positions at which an interrupted run may have left a CSV file: inside
// the header, at its end, inside the first row, at a row boundary, halfway and
// just before the end.
inline std::vector<std::size_t> cut_positions(const std::string& csv) {
  const std::size_t header_end = csv.find('\n') + 1;
  const std::size_t third_row = csv.find('\n', csv.find('\n', header_end) + 1) + 1;
  return {5, header_end, header_end + 11, third_row, csv.size() / 2, csv.size() - 2};
}

// full_dir's sweep.json and trials.digest and the first `cut` bytes of its
// trials.csv (`trials`) in `out`: what a run killed there leaves (its digests
// may run ahead of its rows).
inline void write_cut_sweep(const std::filesystem::path& full_dir, const std::string& trials,
                            std::size_t cut, const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  std::filesystem::copy_file(full_dir / "sweep.json", out / "sweep.json");
  std::filesystem::copy_file(full_dir / "trials.digest", out / "trials.digest");
  std::ofstream(out / "trials.csv", std::ios::binary) << trials.substr(0, cut);
}

}  // namespace ilgap::test
