#include "sim/session/folder_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <thread>
#include <time.h>

#include "sim/hdf5/write_flag.h"

namespace fs = std::filesystem;

namespace perigran {

namespace {

std::mutex g_mutex;
std::map<std::string, std::weak_ptr<FolderLock>>& held_here() {
  static std::map<std::string, std::weak_ptr<FolderLock>> locks;
  return locks;
}

std::string key_of(const fs::path& folder) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(folder, ec);
  return (ec ? folder : canonical).string();
}

std::string read_holder(int fd) {
  char text[512] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  std::string holder = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' '))
    holder.pop_back();
  return holder.empty() ? "another process" : holder;
}

std::string describe_this_process(const std::string& what) {
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char since[64] = "";
  std::strftime(since, sizeof since, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  return "pid " + std::to_string(getpid()) + " on " + host + " (" + what + ", since " + since +
         ")\n";
}

// flock with a short wait: a guardian (below) holds a crashed run's lock for the moments it takes
// to clear run.h5's mark, and a command started just after the crash must not be refused for it.
bool lock_within_a_second(int fd) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return true;
    if (errno != EWOULDBLOCK && errno != EINTR) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

} // namespace

std::shared_ptr<FolderLock> FolderLock::hold(const fs::path& folder, const std::string& what) {
  const std::lock_guard<std::mutex> guard(g_mutex);
  const std::string key = key_of(folder);
  if (auto existing = held_here()[key].lock()) return existing;
  const fs::path path = folder / kLockName;
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(path.string() + ": cannot create the folder's lock file (" +
                             std::strerror(errno) + ")");
  if (!lock_within_a_second(fd)) {
    const int why = errno;
    const std::string holder = read_holder(fd);
    close(fd);
    if (why == EWOULDBLOCK || why == EINTR)
      throw FolderBusy(folder.string() + ": being written by " + holder +
                       "; a second writer is refused (--force included): wait for it to end, "
                       "or stop it");
    throw std::runtime_error(path.string() + ": cannot lock the folder (" + std::strerror(why) +
                             ")");
  }
  const std::string me = describe_this_process(what);
  if (ftruncate(fd, 0) != 0 ||
      pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    // The lock holds without the note; a refused writer then names "another process".
  }
  std::shared_ptr<FolderLock> lock(new FolderLock(folder, fd));
  held_here()[key] = lock;
  return lock;
}

bool FolderLock::held_elsewhere(const fs::path& folder, std::string* holder) {
  {
    const std::lock_guard<std::mutex> guard(g_mutex);
    if (held_here()[key_of(folder)].lock()) return false;
  }
  const int fd = open((folder / kLockName).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  if (held && holder) *holder = read_holder(fd);
  close(fd); // releases the shared lock if it was taken
  return held;
}

FolderLock::~FolderLock() {
  if (guardian_pipe_ >= 0) close(guardian_pipe_);
  if (fd_ >= 0) close(fd_); // releases the lock
}

void FolderLock::watch_for_crash(const fs::path& h5_file, const std::string& resume_hint) {
  if (guardian_pipe_ >= 0) return;
  int ends[2];
  if (pipe2(ends, O_CLOEXEC) != 0) return; // no guardian: info and --resume still clear the mark
  // Everything the guardian needs is made before the fork: after it, in a process forked from a
  // multithreaded one, only system calls are safe (no allocation).
  const std::string lock_path = (folder_ / kLockName).string();
  const std::string file = h5_file.string();
  const std::string note = "perigran: the process " + std::to_string(getpid()) + " writing " +
                           file +
                           " ended without closing it; HDF5's open-for-writing mark was "
                           "cleared, so that every HDF5 reader opens it. ";
  const std::string with_checkpoint = note + resume_hint + "\n";
  const std::string without = note + "It wrote no checkpoint: run it again to have it.\n";
  const std::string checkpoint = (folder_ / "checkpoint.h5").string();
  // Forked twice, so that the guardian belongs to init (or the session's subreaper) and a
  // process that runs many sessions (the tests, Python) is not left with a zombie for each.
  const pid_t pid = fork();
  if (pid < 0) {
    close(ends[0]), close(ends[1]);
    return;
  }
  if (pid > 0) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    close(ends[0]);
    guardian_pipe_ = ends[1];
    return;
  }
  if (fork() != 0) _exit(0); // the intermediate process; on a failed fork no guardian
  {
    // The guardian. It outlives a SIGINT or SIGTERM sent to the run's process group (the run
    // stops cleanly on those and closes the file itself).
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    for (const int signal : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT})
      sigaction(signal, &ignore, nullptr);
    // Keep only stderr and the pipe's read end (as fd 3): the run's lock, files and its other
    // pipes stay the run's alone.
    if (ends[0] != 3) {
      dup2(ends[0], 3);
    } else {
      fcntl(3, F_SETFD, 0);
    }
    close_range(4, ~0U, 0);
    const int null = open("/dev/null", O_RDWR);
    if (null >= 0) dup2(null, 0), dup2(null, 1), close(null);
    char byte = 0;
    ssize_t got;
    bool clean = false;
    while ((got = read(3, &byte, 1)) != 0) {
      if (got < 0 && errno != EINTR) break;
      if (got == 1 && byte == 'c') clean = true;
    }
    if (clean) _exit(0); // the run closed run.h5 itself
    // The pipe's end is closed before the kernel has released the dead run's lock (the release
    // of a file is deferred at exit), so the lock is tried for up to 3 s; still held then,
    // another writer took over (and clears the mark itself: clear_stale_write_flag).
    const int fd = open(lock_path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) _exit(0);
    bool locked = false;
    for (int attempt = 0; attempt < 60 && !locked; ++attempt) {
      locked = flock(fd, LOCK_EX | LOCK_NB) == 0;
      if (!locked) {
        const struct timespec pause { 0, 50'000'000 };
        nanosleep(&pause, nullptr);
      }
    }
    if (!locked) _exit(0);
    if (h5::clear_write_flag(file.c_str()) == h5::WriteFlag::Cleared) {
      const std::string& say = access(checkpoint.c_str(), F_OK) == 0 ? with_checkpoint : without;
      const ssize_t written = write(2, say.data(), say.size());
      (void)written;
    }
    _exit(0);
  }
}

void FolderLock::file_closed() {
  if (guardian_pipe_ < 0) return;
  const char clean = 'c';
  const ssize_t written = write(guardian_pipe_, &clean, 1);
  (void)written;
}

std::string clear_stale_write_flag(const fs::path& h5_file) {
  if (!h5::marked_open_for_writing(h5_file.c_str())) return "";
  std::string holder;
  if (FolderLock::held_elsewhere(h5_file.parent_path(), &holder))
    throw FolderBusy(h5_file.string() + ": being written by " + holder);
  const std::shared_ptr<FolderLock> lock =
      FolderLock::hold(h5_file.parent_path(), "clearing a dead writer's mark");
  if (h5::clear_write_flag(h5_file.c_str()) != h5::WriteFlag::Cleared)
    throw std::runtime_error(h5_file.string() +
                             ": marked open for writing by a process that is gone, and the mark "
                             "cannot be cleared (" +
                             std::strerror(errno) + ")");
  return h5_file.string() +
         ": its writer ended without closing it (killed, or its node failed); HDF5's "
         "open-for-writing mark was cleared";
}

} // namespace perigran
