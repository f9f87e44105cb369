// Append-only results files and their resume (append_file.hpp).
#include "ilgap/append_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>

#include <fmt/format.h>

#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/rng.hpp"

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

void keep_rows(const fs::path& path, const std::string& header,
               const std::vector<std::string>& keys, std::size_t key_fields) {
  const auto start_over = [&] { write_file_atomically(path, header + "\n"); };
  if (!fs::exists(path)) return start_over();
  const std::string text = read_text_file(path);
  if (!text.starts_with(header + "\n")) return start_over();
  // The keys of the complete lines after the header, and where each ends.
  std::vector<std::string> found;
  std::vector<std::size_t> ends;
  for (std::size_t offset = header.size() + 1;;) {
    const auto newline = text.find('\n', offset);
    if (newline == std::string::npos) break;  // a torn last line
    const auto fields = split_csv_record(std::string_view(text).substr(offset, newline - offset),
                                         path.string(), found.size() + 2);
    if (fields.size() < key_fields) return start_over();
    std::string key;
    for (std::size_t f = 0; f < key_fields; ++f) key += (f > 0 ? "," : "") + fields[f];
    found.push_back(std::move(key));
    ends.push_back(newline + 1);
    offset = newline + 1;
  }
  // A file started over by an earlier resume holds the last rows; any other
  // disagreement (a row lost between two appends) starts it over.
  const std::size_t kept = std::min(found.size(), keys.size());
  const auto expected =
      found.size() < keys.size() ? keys.end() - static_cast<std::ptrdiff_t>(kept) : keys.begin();
  if (!std::equal(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(kept), expected))
    return start_over();
  keep_file_prefix(path, kept > 0 ? ends[kept - 1] : header.size() + 1, false, header);
}

// ---- Row digests ------------------------------------------------------------

namespace {

std::string digest_title(const fs::path& path) {
  return "ilgap row digests (FNV-1a 64, chained) of " + path.filename().string();
}

std::uint64_t first_digest(std::string_view header) { return fnv1a(header); }

std::uint64_t next_digest(std::uint64_t previous, std::string_view row) {
  std::string text = fmt::format("{:016x}", previous);
  text += row;
  return fnv1a(text);
}

// The digest lines of the complete lines of `rows`, continuing `chain`.
std::string digest_lines(std::uint64_t& chain, std::string_view rows) {
  std::string text;
  for (std::size_t offset = 0, newline; (newline = rows.find('\n', offset)) != rows.npos;
       offset = newline + 1) {
    chain = next_digest(chain, rows.substr(offset, newline - offset));
    text += fmt::format("{:016x}\n", chain);
  }
  return text;
}

// The digests of `path`'s rows; InputError if the digest file is missing or
// malformed. A torn last digest (its row was never written) is left out.
std::vector<std::uint64_t> read_digests(const fs::path& path) {
  const auto file = digest_path(path);
  if (!fs::exists(file))
    throw InputError(fmt::format(
        "{}: missing; it holds the digests of the rows of {}, which cannot be checked without it",
        file.string(), path.string()));
  const std::string text = read_text_file(file);
  const std::string title = digest_title(path);
  if (!text.starts_with(title + "\n"))
    throw InputError(fmt::format("{}: line 1: expected \"{}\"", file.string(), title));
  std::vector<std::uint64_t> digests;
  std::size_t line = 2;
  for (std::size_t offset = title.size() + 1, newline;
       (newline = text.find('\n', offset)) != std::string::npos; offset = newline + 1, ++line) {
    const std::string_view entry(text.data() + offset, newline - offset);
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(entry.data(), entry.data() + entry.size(), value, 16);
    if (entry.size() != 16 || error != std::errc() || end != entry.data() + entry.size())
      throw InputError(
          fmt::format("{}: line {}: expected 16 hexadecimal digits", file.string(), line));
    digests.push_back(value);
  }
  return digests;
}

// InputError naming the line and field of a NaN or infinite number: ilgap
// writes only finite ones, so the row was edited or its run went wrong.
void require_finite(std::string_view row, const fs::path& path, std::size_t line) {
  std::size_t field = 1;
  for (std::size_t start = 0;; ++field) {
    const auto comma = row.find(',', start);
    const auto cell = row.substr(start, comma == row.npos ? row.npos : comma - start);
    double value = 0;
    const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
    if (error == std::errc() && end == cell.data() + cell.size() && !std::isfinite(value))
      throw InputError(fmt::format("{}: line {}: field {} is {}; ilgap writes only finite numbers",
                                   path.string(), line, field, cell));
    if (comma == row.npos) return;
    start = comma + 1;
  }
}

}  // namespace

fs::path digest_path(const fs::path& path) {
  return path.parent_path() / (path.stem().string() + ".digest");
}

void check_rows(std::string_view text, const fs::path& path) {
  const auto header_end = text.find('\n');
  if (header_end == text.npos || header_end + 1 == text.size()) return;  // no complete row
  const auto digests = read_digests(path);
  std::uint64_t chain = first_digest(text.substr(0, header_end));
  std::size_t row = 0;
  for (std::size_t offset = header_end + 1, newline;
       (newline = text.find('\n', offset)) != text.npos; offset = newline + 1, ++row) {
    const std::size_t line = row + 2;
    const auto entry = text.substr(offset, newline - offset);
    require_finite(entry, path, line);
    if (row >= digests.size())
      throw InputError(
          fmt::format("{}: line {}: a row that ilgap did not write (it has no digest in {}): "
                      "added by hand or from another file; remove it, or use a new --out "
                      "directory",
                      path.string(), line, digest_path(path).string()));
    chain = next_digest(chain, entry);
    if (chain != digests[row])
      throw InputError(
          fmt::format("{}: line {}: the row differs from the one ilgap wrote (its digest in {} "
                      "does not match): edited, moved or from another file; restore it, or use "
                      "a new --out directory",
                      path.string(), line, digest_path(path).string()));
  }
}

void start_checked_file(const fs::path& path, const std::string& header) {
  write_file_atomically(digest_path(path), digest_title(path) + "\n");
  write_file_atomically(path, header + "\n");
}

void write_checked_file(const fs::path& path, const std::string& text) {
  const auto header_end = text.find('\n');
  std::uint64_t chain = first_digest(std::string_view(text).substr(0, header_end));
  const std::string digests =
      header_end == std::string::npos
          ? std::string()
          : digest_lines(chain, std::string_view(text).substr(header_end + 1));
  write_file_atomically(digest_path(path), digest_title(path) + "\n" + digests);
  write_file_atomically(path, text);
}

void keep_checked_prefix(const fs::path& path, std::size_t bytes, bool torn_header,
                         const std::string& header) {
  keep_file_prefix(path, bytes, torn_header, header);
  const std::string kept = read_text_file(path);
  const auto rows = static_cast<std::size_t>(std::count(kept.begin(), kept.end(), '\n'));
  std::string digests = digest_title(path) + "\n";
  if (rows > 1) {
    const auto all = read_digests(path);
    for (std::size_t i = 0; i + 1 < rows; ++i) digests += fmt::format("{:016x}\n", all.at(i));
  }
  write_file_atomically(digest_path(path), digests);
}

CheckedAppendFile::CheckedAppendFile(const fs::path& path, const std::string& header)
    : digests_(digest_path(path)), rows_(path) {
  const auto digests = read_digests(path);
  chain_ = digests.empty() ? first_digest(header) : digests.back();
}

void CheckedAppendFile::append(std::string_view rows) {
  digests_.append(digest_lines(chain_, rows));
  rows_.append(rows);
}

}  // namespace ilgap
