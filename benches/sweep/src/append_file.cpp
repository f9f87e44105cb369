// Append-only results files and their resume (append_file.hpp).
#include "ilgap/append_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

namespace ilgap {

namespace fs = std::filesystem;

AppendFile::AppendFile(fs::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    throw IoError(
        fmt::format("{}: cannot open for appending: {}", path_.string(), std::strerror(errno)));
}

AppendFile::~AppendFile() { ::close(fd_); }

void AppendFile::append(std::string_view text) {
  while (!text.empty()) {
    const auto written = ::write(fd_, text.data(), text.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0)
      throw IoError(
          fmt::format("{}: write failed: {} (the file keeps the trials written "
                      "before; --resume continues it)",
                      path_.string(), std::strerror(errno)));
    text.remove_prefix(static_cast<std::size_t>(written));
  }
}

void AppendFile::sync() {
  if (::fsync(fd_) != 0)
    throw IoError(fmt::format("{}: fsync failed: {}", path_.string(), std::strerror(errno)));
}

PeriodicSync::PeriodicSync(std::vector<AppendFile*> files,
                           std::chrono::steady_clock::duration interval)
    : files_(std::move(files)), interval_(interval), last_(std::chrono::steady_clock::now()) {}

void PeriodicSync::sync_if_due() {
  if (std::chrono::steady_clock::now() - last_ >= interval_) sync();
}

void PeriodicSync::sync() {
  for (auto* file : files_) file->sync();
  last_ = std::chrono::steady_clock::now();
}

ResumePrefix scan_resume_prefix(std::string_view text, const fs::path& path,
                                const std::string& header, const std::vector<TaskRows>& tasks,
                                const RowKey& row_key) {
  const std::string head = header + "\n";
  if (!text.starts_with(head)) {
    if (std::string_view(head).starts_with(text)) return {0, 0, true, {}};
    throw InputError(fmt::format("{}: line 1: expected the header \"{}\"", path.string(), header));
  }
  ResumePrefix prefix{0, head.size(), false, {}};
  std::size_t line_number = 2;
  // The key of the complete line at `offset`, if there is one (a torn last
  // line is none: its task runs again).
  const auto key_at = [&](std::size_t offset, std::size_t& next) -> std::optional<std::string> {
    const auto newline = text.find('\n', offset);
    if (newline == std::string_view::npos) return std::nullopt;
    next = newline + 1;
    return row_key(text.substr(offset, newline - offset), line_number);
  };
  const auto misplaced = [&] {
    return InputError(
        fmt::format("{}: line {}: row does not belong to this run at this "
                    "position; use a new --out directory",
                    path.string(), line_number));
  };
  for (const TaskRows& task : tasks) {
    std::size_t end = prefix.bytes, rows = 0;  // after the task's rows found so far
    while (task.repeated || rows < task.keys.size()) {
      std::size_t next = 0;
      const auto key = key_at(end, next);
      if (!key) break;
      if (*key != task.keys[task.repeated ? 0 : rows]) {
        if (task.repeated && rows > 0) break;  // the next task's first row
        throw misplaced();
      }
      end = next;
      ++rows;
      ++line_number;
    }
    if (task.repeated ? rows == 0 : rows < task.keys.size()) break;
    prefix.bytes = end;
    prefix.ends.push_back(end);
    ++prefix.tasks;
  }
  return prefix;
}

void keep_file_prefix(const fs::path& path, std::size_t bytes, bool torn_header,
                      const std::string& header) {
  if (torn_header) return write_file_atomically(path, header + "\n");
  std::error_code error;
  fs::resize_file(path, bytes, error);
  if (error)
    throw IoError(fmt::format("{}: cannot cut back to its {} complete bytes: {}", path.string(),
                              bytes, error.message()));
}

void keep_rows(const fs::path& path, std::size_t rows, const std::string& header) {
  if (!fs::exists(path)) return write_file_atomically(path, header + "\n");
  const std::string text = read_text_file(path);
  std::size_t offset = 0;
  for (std::size_t line = 0; line <= rows; ++line) {
    const auto newline = text.find('\n', offset);
    if (newline == std::string::npos) return write_file_atomically(path, header + "\n");
    offset = newline + 1;
  }
  keep_file_prefix(path, offset, false, header);
}

}  // namespace ilgap
