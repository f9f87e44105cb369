#pragma once
// Shared by the fuzz targets: what counts as a finding.
//
// A reader may reject its input only with ilgap::InputError (the CLI's exit
// code 2). Any other exception escapes the target, and libFuzzer reports it as
// a crash, as it does for ASan/UBSan reports, leaks and timeouts.

#include <cstddef>
#include <cstdint>
#include <string>

namespace ilgap::fuzz {

// Instances whose policy tables exceed this are legal (build_mdp accepts up to
// 8 GiB) but would only measure the allocator: the targets skip them, and
// tests/unit/test_errors.cpp covers the size check itself.
inline constexpr double kMaxFuzzTableBytes = 64.0 * 1024 * 1024;

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace ilgap::fuzz
