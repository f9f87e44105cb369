#include "ilgap/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <system_error>

#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

// The file this code was loaded from: a shared object (the Python module)
// as the dynamic loader names it, else the running executable. dladdr names
// the main program only by its argv[0], which need not be a path.
std::filesystem::path code_file() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&data_dir), &info) != 0 && info.dli_fname != nullptr) {
    const std::string name = info.dli_fname;
    if (name.find(".so") != std::string::npos) return name;
  }
  std::error_code error;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : executable;
}

bool holds_data(const std::filesystem::path& directory) {
  std::error_code error;
  return std::filesystem::is_directory(directory / "sweeps", error);
}

}  // namespace

std::filesystem::path data_dir() {
  if (const char* configured = std::getenv("ILGAP_DATA_DIR");
      configured != nullptr && *configured != '\0') {
    if (!holds_data(configured))
      throw InputError(std::string("ILGAP_DATA_DIR: ") + configured +
                       " holds no sweeps/ directory (it should name PREFIX/share/ilgap)");
    return configured;
  }
  const std::filesystem::path file = code_file();
  for (auto directory = file.parent_path(); !directory.empty();
       directory = directory.parent_path()) {
    if (holds_data(directory / "share" / "ilgap")) return directory / "share" / "ilgap";
    if (directory == directory.root_path()) break;
  }
  throw InputError("ilgap's data (share/ilgap/sweeps) was not found beside or above " +
                   file.string() + "; set ILGAP_DATA_DIR to the installed share/ilgap");
}

std::filesystem::path preset_dir() { return data_dir() / "sweeps"; }

std::filesystem::path walker_data_dir() { return data_dir() / "walkers"; }

}  // namespace ilgap
