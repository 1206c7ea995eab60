#pragma once
// Outputs are written whole or not at all.
// - A file: written to a temporary file beside it, created exclusively under a random name
//   (never through a link someone planted), flushed to disk, then renamed over the target.
// - A run's output folder: written whole into a new folder beside it, which then takes the old
//   folder's place in one atomic exchange, so the folder never holds a new trace.csv beside an
//   old summary.json. The old content is removed afterwards. Until then the old folder is
//   untouched; a staging folder left by an error or a signal is removed (common/cleanup.h), and
//   one left by a process that was killed outright is removed by the next run.
#include <cstddef>
#include <string>

namespace ecpd::reports {

// Writes `content` to `path` atomically. Throws InputError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& content);

// The same for a file written in pieces (a long trace.csv, never whole in memory): the
// temporary file is created at once, appended to, and renamed over `path` by commit(). Until
// then `path` is untouched; the destructor removes the temporary file unless committed.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);  // throws InputError naming the path
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(const char* data, std::size_t bytes);  // throws InputError naming the path
  void write(const std::string& piece) { write(piece.data(), piece.size()); }
  void commit();  // flushed to disk, then renamed over the target

 private:
  std::string path_, temp_;
  int fd_ = -1;
};

class OutputFolder {
 public:
  // Checks `dir` before any work is done: it must be absent, empty, or an earlier output of
  // ecpd (ecpd replaces it whole, so a folder of other files is refused), and its parent
  // writable. Creates the staging folder. Throws InputError naming --out and the reason.
  explicit OutputFolder(const std::string& dir);
  ~OutputFolder();  // removes the staging folder unless committed
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Where the run writes its files now.
  const std::string& staging() const { return staging_; }
  // Puts the staged folder in place of `dir`, all at once.
  void commit();

 private:
  std::string dir_, staging_;
  bool committed_ = false;
};

// Creates a folder (and its parents) inside an output being written. Throws InputError.
void prepareOutputDirectory(const std::string& dir);

// Checks that `dir` exists, is a folder and is writable (it is not created: it holds the
// inputs of `ecpd report`). Throws InputError naming the folder and the reason.
void requireWritableDirectory(const std::string& dir);

}  // namespace ecpd::reports
