#pragma once
// Runs the ilgap binary in a shell and captures its exit code and output.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// The binary under test: this build's, or $ILGAP_TEST_BINARY (to run the
// CLI tests against another build, e.g. to see a test fail before a fix).
inline std::string ilgap_binary() {
  const char* other = std::getenv("ILGAP_TEST_BINARY");
  return other != nullptr && *other != '\0' ? other : ILGAP_BINARY;
}

// `arguments` is appended to the binary path verbatim (shell syntax).
inline Run run_ilgap(const std::string& arguments) {
  TempDir scratch("run");
  const auto out = scratch / "stdout", err = scratch / "stderr";
  const std::string command =
      ilgap_binary() + " " + arguments + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

// Runs ilgap with `arguments` and SIGKILLs it after `seconds` if it is still
// running (an interrupted sweep for the resume tests); output discarded.
inline void run_ilgap_killed_after(double seconds, const std::string& arguments) {
  const std::string command = "timeout -s KILL " + std::to_string(seconds) + " " + ilgap_binary() +
                              " " + arguments + " >/dev/null 2>&1";
  (void)std::system(command.c_str());
}

// Starts ilgap with `arguments` (no shell, so signals reach it directly),
// stdout to /dev/null and stderr into `err`; -1 if it cannot start.
inline pid_t spawn_ilgap(const std::vector<std::string>& arguments,
                         const std::filesystem::path& err) {
  const std::string binary = ilgap_binary();
  std::vector<std::string> words = {binary};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, binary.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  return spawned == 0 ? pid : -1;
}

inline std::size_t line_count(const std::filesystem::path& path) {
  const std::string text = slurp(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace ilgap::test
