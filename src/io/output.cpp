#include "io/output.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include "io/error.h"

namespace hevsim::io {

namespace fs = std::filesystem;

namespace {
std::mutex inputs_mutex;
std::set<std::pair<dev_t, ino_t>>& inputs() {
  static std::set<std::pair<dev_t, ino_t>> s;
  return s;
}
}  // namespace

void note_input_file(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return;
  const std::lock_guard lock(inputs_mutex);
  inputs().emplace(st.st_dev, st.st_ino);
}

void check_output_file(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw DataError(file.string() + ": is a folder (expected the name of a file to write)");
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return;  // nothing there yet
  const std::lock_guard lock(inputs_mutex);
  if (inputs().contains({st.st_dev, st.st_ino}))
    throw DataError(file.string() + ": is an input file of this run (refusing to write over it; choose another "
                                    "output name)");
}

StagedFolder::StagedFolder(fs::path target, fs::path marker) : target_(std::move(target)), marker_(std::move(marker)) {
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    if (!fs::is_directory(target_, ec)) throw DataError(target_.string() + ": exists and is not a folder");
    if (!fs::is_empty(target_, ec) && !fs::exists(target_ / marker_, ec))
      throw DataError(target_.string() + ": the folder exists and holds no earlier run (no " + marker_.string() +
                      "): refusing to replace it; give a new or empty folder");
  }
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  std::string name = (parent / ("." + target_.filename().string() + ".tmpXXXXXX")).string();
  if (!::mkdtemp(name.data()))
    throw DataError(target_.string() + ": cannot create a folder beside it: " + std::strerror(errno));
  staging_ = name;
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(target_, ec)) {
    // The earlier run is moved aside first, then removed: the target is one run or the other.
    std::string name = (staging_.parent_path() / ("." + target_.filename().string() + ".oldXXXXXX")).string();
    if (!::mkdtemp(name.data())) throw DataError(target_.string() + ": cannot move the earlier run aside: " + std::strerror(errno));
    old = fs::path(name) / "run";
    fs::rename(target_, old, ec);
    if (ec) throw DataError(target_.string() + ": cannot move the earlier run aside: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) throw DataError(target_.string() + ": cannot move the new run into place: " + ec.message());
  committed_ = true;
  if (!old.empty()) fs::remove_all(old.parent_path(), ec);
}

}  // namespace hevsim::io
