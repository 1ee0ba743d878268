#include "io/output.h"

#include <pthread.h>
#include <signal.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <string>
#include <thread>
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
// The temporary outputs that exist now (for the interrupt's cleanup).
std::mutex temporaries_mutex;
std::set<std::string>& temporaries() {
  static std::set<std::string> s;
  return s;
}

sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

// The watcher thread starts with the first temporary output: most commands write none, and
// starting a thread (its stack mapped, its pages touched) is a noticeable part of the start-up.
std::atomic<bool> cleanup_installed{false};
std::atomic<bool> watcher_running{false};
pthread_t watcher_thread;  // set before watcher_running

[[noreturn]] void clean_up_and_die(int sig) {
  {
    // Held to the end: no output moves into place or registers meanwhile.
    const std::lock_guard lock(temporaries_mutex);
    std::error_code ec;
    for (const auto& p : temporaries()) fs::remove_all(p, ec);
    // Die of the signal itself: its default action, unblocked on this thread.
    ::signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    ::pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    ::raise(sig);
  }
  std::_Exit(128 + sig);
}

// Only async-signal-safe calls. With no watcher there is nothing to remove: the signal's default
// action. With one, a thread started before it (which does not block the signals) hands the
// signal on to it.
extern "C" void on_interrupt(int sig) {
  if (watcher_running.load()) {
    ::pthread_kill(watcher_thread, sig);
    return;
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// Called with temporaries_mutex held, before a temporary is registered.
void start_watcher_locked() {
  if (!cleanup_installed.load() || watcher_running.load()) return;
  const sigset_t set = interrupt_signals();
  // Blocked in this thread and every thread it starts from now on; the watcher waits for them.
  if (::pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
  std::thread watcher([set] {
    int sig = 0;
    while (::sigwait(&set, &sig) != 0) {
    }
    clean_up_and_die(sig);
  });
  watcher_thread = watcher.native_handle();
  watcher.detach();
  watcher_running.store(true);
}
}  // namespace

void install_interrupt_cleanup() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  action.sa_flags = SA_RESTART;  // a system call the handler interrupts goes on (no EINTR error meanwhile)
  sigemptyset(&action.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &action, nullptr);
  cleanup_installed.store(true);
}

void register_temporary(const fs::path& path) {
  const std::lock_guard lock(temporaries_mutex);
  start_watcher_locked();
  temporaries().insert(path.string());
}

void unregister_temporary(const fs::path& path) {
  const std::lock_guard lock(temporaries_mutex);
  temporaries().erase(path.string());
}

namespace {
void remember_input(const struct stat& st) {
  const std::lock_guard lock(inputs_mutex);
  inputs().emplace(st.st_dev, st.st_ino);
}
}  // namespace

void note_input_file(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) == 0) remember_input(st);
}

std::string read_input_file(const fs::path& file, std::string_view expected) {
  // One open, one fstat (the size, and the identity note_input_file keeps) and one read: no
  // stream buffers, no copy of the text.
  const auto refuse = [&] { fail(file, 0, "", "cannot open the file (expected " + std::string(expected) + ")"); };
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) refuse();
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } close_it{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) refuse();
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));  // the size fstat gave (an input is not being written)
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) refuse();
    if (n == 0) break;  // shorter than fstat said
    done += static_cast<std::size_t>(n);
  }
  text.resize(done);
  remember_input(st);
  return text;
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
  {
    const std::lock_guard lock(temporaries_mutex);  // made and registered at once
    start_watcher_locked();
    if (!::mkdtemp(name.data()))
      throw DataError(target_.string() + ": cannot create a folder beside it: " + std::strerror(errno));
    staging_ = name;
    temporaries().insert(staging_.string());
  }
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  unregister_temporary(staging_);
}

void StagedFolder::commit() {
  // An interrupt waits until the new run is in place (the earlier run is never left aside).
  std::unique_lock lock(temporaries_mutex);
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
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);  // the earlier run back in its place
    throw DataError(target_.string() + ": cannot move the new run into place: " + ec.message());
  }
  committed_ = true;
  temporaries().erase(staging_.string());
  if (!old.empty()) temporaries().insert(old.parent_path().string());
  lock.unlock();
  if (!old.empty()) {
    fs::remove_all(old.parent_path(), ec);
    unregister_temporary(old.parent_path());
  }
}

}  // namespace hevsim::io
