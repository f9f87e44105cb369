#pragma once
// Where ilgap finds the data it ships: the sweep presets (sweeps/) and the
// walker models and experts (walkers/). Never a path compiled in from the
// source tree, so an installed or moved ilgap finds its own copy.

#include <filesystem>

namespace ilgap {

// $ILGAP_DATA_DIR if set; otherwise the nearest share/ilgap (holding sweeps/)
// in the directory of the file that holds this code or in one of its parents:
// PREFIX/bin/ilgap finds PREFIX/share/ilgap, the build tree's build/ilgap and
// build/python/ilgap/_ilgap*.so find build/share/ilgap, and an installed
// Python module finds PREFIX/share/ilgap. Throws InputError naming the places
// searched when there is none.
std::filesystem::path data_dir();

// data_dir() / "sweeps": the tabular presets, with linear/, walkers/, compass/.
std::filesystem::path preset_dir();
// data_dir() / "walkers": MJCF models, experts, the compass-gait instance.
std::filesystem::path walker_data_dir();

}  // namespace ilgap
