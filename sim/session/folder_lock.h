// One writer a folder. A run, an ensemble or a sweep that writes into a folder holds an exclusive
// lock on FOLDER/.perigran-lock (flock(2)) for as long as it writes; the kernel releases it when
// the process ends, however it ends. The file names the holder (pid, host, what it runs), so a
// second writer is refused with who holds the folder: `--force` included, which would otherwise
// replace the files under a live run. In one process the lock is shared (a run inside an
// ensemble's folder, a resumed run whose command took the lock first).
//
// A guardian (watch_for_crash) goes with a run's lock: a process forked when the run starts that
// waits for the run's process to end. If it ended without closing run.h5 (SIGKILL, the OOM
// killer), the guardian takes the lock, clears HDF5's "open for writing" mark of run.h5
// (sim/hdf5/write_flag.h), so that every HDF5 reader opens the file again, and says on stderr
// how to continue the run. A failure of the whole node leaves the mark; `perigran info` and
// `--resume` then clear it (clear_stale_write_flag).
#pragma once
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace perigran {

// The folder is being written by another process; the message names it.
struct FolderBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class FolderLock {
public:
  // Takes the folder's lock (creating the folder's lock file), or shares the one this process
  // holds. `what` says what writes there ("perigran run", "perigran ensemble"). Throws FolderBusy
  // if another process holds it, std::runtime_error if the lock file cannot be made.
  static std::shared_ptr<FolderLock> hold(const std::filesystem::path& folder,
                                          const std::string& what);
  // Whether another process holds the folder's lock now (for readers: info, analyze).
  static bool held_elsewhere(const std::filesystem::path& folder, std::string* holder = nullptr);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& folder() const { return folder_; }

  // Forks the guardian of `h5_file` (run.h5 in this folder): see above. Once a lock.
  void watch_for_crash(const std::filesystem::path& h5_file, const std::string& resume_hint);
  // Tells the guardian that run.h5 was closed: it then ends without touching anything.
  void file_closed();

private:
  FolderLock(std::filesystem::path folder, int fd) : folder_(std::move(folder)), fd_(fd) {}
  std::filesystem::path folder_;
  int fd_ = -1;
  int guardian_pipe_ = -1; // write end; the guardian sees EOF when this process ends
};

inline constexpr const char* kLockName = ".perigran-lock";

// If `h5_file` is marked open for writing and no process holds its folder's lock, clears the mark
// (the writer is gone) and returns a sentence saying so; "" if there was nothing to clear. Throws
// FolderBusy if a live writer holds the folder.
std::string clear_stale_write_flag(const std::filesystem::path& h5_file);

} // namespace perigran
