#pragma once
// Runs the ilgap binary in a shell and captures its exit code and output.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace ilgap::test {

struct Run {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A fresh, empty directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("ilgap-test-" + tag + "-" + std::to_string(std::rand()) + "-" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A path in single quotes for the shell (appended piecewise: GCC 12 warns
// falsely, -Wrestrict, on "'" + std::string + "'").
inline std::string quoted(const std::filesystem::path& path) {
  std::string text = "'";
  text += path.string();
  text += '\'';
  return text;
}

// `arguments` is appended to the binary path verbatim (shell syntax).
inline Run run_ilgap(const std::string& arguments) {
  TempDir scratch("run");
  const auto out = scratch / "stdout", err = scratch / "stderr";
  const std::string command =
      std::string(ILGAP_BINARY) + " " + arguments + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

// Runs ilgap with `arguments` and SIGKILLs it after `seconds` if it is still
// running (an interrupted sweep for the resume tests); output discarded.
inline void run_ilgap_killed_after(double seconds, const std::string& arguments) {
  const std::string command = "timeout -s KILL " + std::to_string(seconds) + " " + ILGAP_BINARY +
                              " " + arguments + " >/dev/null 2>&1";
  (void)std::system(command.c_str());
}

}  // namespace ilgap::test
