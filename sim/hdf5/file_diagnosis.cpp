#include "sim/hdf5/file_diagnosis.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace perigran {

std::string why_hdf5_unreadable(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return errno == ENOENT ? "no such file"
                           : std::string("cannot be read: ") + std::strerror(errno);
  if (S_ISDIR(st.st_mode)) return "is a folder, not a file";
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return std::string("cannot be read: ") + std::strerror(errno);
  // HDF5's signature sits at offset 0 (or 512, 1024, ... after a user block).
  static const unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  bool hdf5 = false;
  for (off_t at = 0; !hdf5 && at + 8 <= st.st_size; at = at ? 2 * at : 512) {
    unsigned char head[8];
    if (::pread(fd, head, 8, at) != 8) break;
    hdf5 = std::memcmp(head, signature, 8) == 0;
  }
  // HDF5 1.10+ holds an flock on a file open for writing: a running perigran still writes it.
  const bool locked = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  if (st.st_size == 0) return "is empty (a run that has only just started, or a failed write)";
  if (locked)
    return "is being written by another process (it holds the file's lock); read it when the run "
           "has finished";
  if (!hdf5) return "is not an HDF5 file (no HDF5 signature)";
  return "is an HDF5 file that cannot be opened (damaged or cut short?)";
}

} // namespace perigran
