#pragma once
// Append-only results files (trials.csv, timings.csv, failures.csv,
// curves.csv of the tabular, linear and walker sweeps): written one block per
// task with write(2), synced at least every second, and on --resume scanned
// for the longest prefix of whole tasks and cut back to it. What a task's
// rows are is the caller's (TaskRows, RowKey).
//
// Failures of the system (write, fsync, truncate) are IoErrors naming the
// file; a file that is not a prefix of this run's is an InputError.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace ilgap {

// An append-only file written with write(2), one call per block (retried on
// short writes), so that a killed process leaves whole blocks and at most one
// torn last one.
class AppendFile {
 public:
  explicit AppendFile(std::filesystem::path path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void append(std::string_view text);
  void sync();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// Syncs a set of files together, at most once per `interval` through
// sync_if_due() and unconditionally through sync(): a power cut loses at most
// the last interval's trials.
class PeriodicSync {
 public:
  explicit PeriodicSync(std::vector<AppendFile*> files,
                        std::chrono::steady_clock::duration interval = std::chrono::seconds(1));
  void sync_if_due();
  void sync();

 private:
  std::vector<AppendFile*> files_;
  std::chrono::steady_clock::duration interval_;
  std::chrono::steady_clock::time_point last_;
};

// The rows one task appends, by their keys (RowKey).
struct TaskRows {
  std::vector<std::string> keys;  // in order; none for a task that appends no rows (a failed trial)
  bool repeated = false;          // one key, on any positive number of consecutive rows
};

// The key of the row on one complete line (without its newline), which says
// which task and row it is; throws InputError naming the file and line for a
// malformed row.
using RowKey = std::function<std::string(std::string_view line, std::size_t line_number)>;

struct ResumePrefix {
  std::size_t tasks = 0;          // leading tasks whose rows the text holds complete
  std::size_t bytes = 0;          // the length of the text that holds them, header included
  bool torn_header = false;       // the text is a strict prefix of the header
  std::vector<std::size_t> ends;  // where each complete task's rows end in the text
};

// The longest prefix of `tasks` whose rows follow `header` in `text` (the
// content of `path`), in order. A torn last line ends the scan (its task runs
// again); a complete row that is not the next one expected is an InputError
// (the file of another run, or of another order), as is another header.
ResumePrefix scan_resume_prefix(std::string_view text, const std::filesystem::path& path,
                                const std::string& header, const std::vector<TaskRows>& tasks,
                                const RowKey& row_key);

// Keeps the first `bytes` of the file at `path` (the complete tasks a scan
// found), or rewrites it as `header` alone when it held only a torn header.
void keep_file_prefix(const std::filesystem::path& path, std::size_t bytes, bool torn_header,
                      const std::string& header);
// ---- Row digests ------------------------------------------------------------
// A results file of rows under a header (every trials.csv) keeps, beside it,
// a digest file (trials.csv -> trials.digest): a title line, then one line
// per row, the 64-bit FNV-1a hash of the previous digest and the row, so that
// an edited row, a row added by hand or copied from another file, a removed
// or reordered row is found, at its line, by resume, merge and plot. It
// guards against accidents, not against a forger, who can recompute it. The
// rows file itself is unchanged. A block's digests are written before its
// rows: a killed writer leaves digests of rows it never wrote, which are
// ignored and cut on resume, never rows without digests.

// DIR/STEM.digest for DIR/STEM.csv.
std::filesystem::path digest_path(const std::filesystem::path& path);
// Checks the complete rows of `text` (the content of `path`, header first)
// against their digests; InputError naming the first line whose row differs
// from what ilgap wrote, has no digest, or holds a field that is NaN or
// infinite. A torn last line is not checked (a resume cuts it).
void check_rows(std::string_view text, const std::filesystem::path& path);
// Writes `header` into a new rows file and its empty digest file.
void start_checked_file(const std::filesystem::path& path, const std::string& header);
// write_file_atomically for a whole rows file (a merge), with its digests.
void write_checked_file(const std::filesystem::path& path, const std::string& text);
// keep_file_prefix for a rows file and its digests.
void keep_checked_prefix(const std::filesystem::path& path, std::size_t bytes, bool torn_header,
                         const std::string& header);

// An AppendFile of rows and its digest file, continuing the digest chain of
// the rows `path` holds (as start_checked_file or keep_checked_prefix left
// them). append() takes whole lines.
class CheckedAppendFile {
 public:
  CheckedAppendFile(const std::filesystem::path& path, const std::string& header);
  void append(std::string_view rows);
  // For PeriodicSync: the digests first.
  std::vector<AppendFile*> files() { return {&digests_, &rows_}; }

 private:
  AppendFile digests_, rows_;
  std::uint64_t chain_ = 0;
};

// A file of one line per row after `header` (timings.csv, prefix.csv) kept
// for a resume whose kept rows have `keys`, in order; a line's key is its
// first `key_fields` fields. The file is cut to keys.size() rows, or, if
// shorter, kept when its rows are the last ones (a file an earlier resume
// started over); otherwise started over (header only) rather than misaligned.
void keep_rows(const std::filesystem::path& path, const std::string& header,
               const std::vector<std::string>& keys, std::size_t key_fields);

}  // namespace ilgap
