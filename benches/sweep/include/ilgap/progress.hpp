#pragma once
// Progress of a long run on stderr: an updating line on a terminal, periodic
// plain lines otherwise.

#include <chrono>
#include <cstddef>
#include <string>

namespace ilgap {

class Progress {
 public:
  Progress(std::string label, std::size_t total, std::size_t already_done, bool enabled);
  void update(std::size_t done);  // cheap; prints at most a few times per second
  void finish(std::size_t done);

 private:
  void print(std::size_t done, bool final);
  std::string label_;
  std::size_t total_, start_done_;
  bool enabled_, terminal_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace ilgap
