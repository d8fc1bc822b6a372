// HDF5's "open for writing" mark: a file in the newest format (superblock version 2 or 3, which
// SWMR needs) carries file-consistency flags in its superblock, set while a writer has it open
// and cleared when it closes the file. A writer that dies without closing it (SIGKILL, the OOM
// killer, a node that fails) leaves them set, and every HDF5 reader but a SWMR one then refuses
// the file ("file is already open for write"): h5clear -s clears them. This is that, for the one
// superblock layout perigran writes, without the HDF5 library: the run's guardian process
// (sim/session/folder_lock.h) calls it after its writer is gone, and a forked process may not
// call into HDF5. The layout (HDF5 File Format Specification, version 3.0, "Superblock"):
//   0  signature \x89 H D F \r \n \x1a \n       8  version (2 or 3)
//   9  size of offsets (8)                     10  size of lengths (8)
//   11 file consistency flags                  12  base, extension, end-of-file and root object
//   header addresses (4 × 8 bytes)             44  checksum: Jenkins' lookup3 of bytes 0–43.
#pragma once
#include <cstddef>
#include <cstdint>

namespace perigran::h5 {

// Jenkins' lookup3 hash (hashlittle, byte by byte), HDF5's metadata checksum.
std::uint32_t lookup3(const unsigned char* data, std::size_t length, std::uint32_t initval = 0);

enum class WriteFlag {
  Clear,      // not marked open (nothing done)
  Cleared,    // was marked open; the flags are now 0 and the file is synced
  NotOurs,    // not a file of that layout (an older format has no flags; or not HDF5)
  Unreadable, // cannot be opened, read or written (errno says why)
};

// Clears the consistency flags of the HDF5 file at `path` if they are set, and raises its
// end-of-file address to the file's size where it is less (h5clear -s --increment). Uses only
// system calls (no allocation), so that a process forked from a multithreaded one may call it.
WriteFlag clear_write_flag(const char* path);

// Whether the file's superblock marks it open for writing (false for other layouts).
bool marked_open_for_writing(const char* path);

} // namespace perigran::h5
