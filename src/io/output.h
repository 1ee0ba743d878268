#pragma once
// Output safety: the files a run read are remembered, so that no output is written over one of
// them (a --report onto vehicle.toml); a folder of many outputs (a study) is written into a
// fresh staging folder beside its target and moved into place at the end.
#include <filesystem>
#include <string>
#include <string_view>

namespace hevsim::io {

// Remembers a file read as input (the TOML and CSV readers call it; thread-safe).
void note_input_file(const std::filesystem::path& file);

// The whole text of an input file, remembered as an input (note_input_file). A DataError naming
// the file when it cannot be opened or read: "cannot open the file (expected <expected>)".
std::string read_input_file(const std::filesystem::path& file, std::string_view expected);

// Refuses (DataError naming the path) an output onto a folder or onto a file this process read
// as input (the same file by device and inode, so links and other spellings count too).
void check_output_file(const std::filesystem::path& file);

// Temporary outputs (staging folders, temporary files) are registered while they exist so that
// an interrupt removes them. install_interrupt_cleanup() (once, first thing in main) handles
// SIGINT, SIGTERM and SIGHUP: with no temporary registered yet, by their default action. The
// first registration blocks them in the registering thread (and the threads it starts later)
// and starts a thread that waits for them; there, outside any signal handler, it removes every
// registered path and then dies of the signal (exit status 128 + signal, as without cleanup).
// Without install_interrupt_cleanup() (the Python module) the signals are left alone.
void install_interrupt_cleanup();
void register_temporary(const std::filesystem::path& path);
void unregister_temporary(const std::filesystem::path& path);

// A folder written as a whole: files go to staging() (a new hidden folder beside the target,
// made by mkdtemp), commit() puts it in the target's place. A target that exists must be an
// earlier run's folder (holding `marker`): it is replaced whole, so that an interrupted run
// never leaves a mix of two runs. Without commit() the staging folder is removed.
class StagedFolder {
 public:
  StagedFolder(std::filesystem::path target, std::filesystem::path marker);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  const std::filesystem::path& staging() const { return staging_; }
  void commit();

 private:
  std::filesystem::path target_, marker_, staging_;
  bool committed_ = false;
};

}  // namespace hevsim::io
