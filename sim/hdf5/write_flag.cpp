#include "sim/hdf5/write_flag.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>

namespace perigran::h5 {

namespace {

constexpr std::uint32_t rot(std::uint32_t x, int k) {
  return (x << k) | (x >> (32 - k));
}

void mix(std::uint32_t& a, std::uint32_t& b, std::uint32_t& c) {
  a -= c, a ^= rot(c, 4), c += b;
  b -= a, b ^= rot(a, 6), a += c;
  c -= b, c ^= rot(b, 8), b += a;
  a -= c, a ^= rot(c, 16), c += b;
  b -= a, b ^= rot(a, 19), a += c;
  c -= b, c ^= rot(b, 4), b += a;
}

void final_mix(std::uint32_t& a, std::uint32_t& b, std::uint32_t& c) {
  c ^= b, c -= rot(b, 14);
  a ^= c, a -= rot(c, 11);
  b ^= a, b -= rot(a, 25);
  c ^= b, c -= rot(b, 16);
  a ^= c, a -= rot(c, 4);
  b ^= a, b -= rot(a, 14);
  c ^= b, c -= rot(b, 24);
}

constexpr unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kFlags = 11, kEndOfFile = 28, kChecked = 44, kSuperblock = 48;

std::uint32_t stored_checksum(const unsigned char* s) {
  return static_cast<std::uint32_t>(s[kChecked]) |
         static_cast<std::uint32_t>(s[kChecked + 1]) << 8 |
         static_cast<std::uint32_t>(s[kChecked + 2]) << 16 |
         static_cast<std::uint32_t>(s[kChecked + 3]) << 24;
}

// The superblock at the file's start, if it has the layout above and its checksum holds.
bool read_superblock(int fd, unsigned char* s) {
  if (pread(fd, s, kSuperblock, 0) != static_cast<ssize_t>(kSuperblock)) return false;
  if (std::memcmp(s, kSignature, sizeof kSignature) != 0) return false;
  if ((s[8] != 2 && s[8] != 3) || s[9] != 8 || s[10] != 8) return false;
  return lookup3(s, kChecked) == stored_checksum(s);
}

} // namespace

std::uint32_t lookup3(const unsigned char* k, std::size_t length, std::uint32_t initval) {
  std::uint32_t a, b, c;
  a = b = c = 0xdeadbeef + static_cast<std::uint32_t>(length) + initval;
  auto word = [](const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
  };
  while (length > 12) {
    a += word(k), b += word(k + 4), c += word(k + 8);
    mix(a, b, c);
    length -= 12, k += 12;
  }
  if (length == 0) return c;
  // The last 1–12 bytes, each into its word at its place (the rest counts as 0).
  unsigned char tail[12] = {};
  std::memcpy(tail, k, length);
  a += word(tail), b += word(tail + 4), c += word(tail + 8);
  final_mix(a, b, c);
  return c;
}

WriteFlag clear_write_flag(const char* path) {
  const int fd = open(path, O_RDWR | O_CLOEXEC);
  if (fd < 0) return WriteFlag::Unreadable;
  unsigned char s[kSuperblock];
  WriteFlag result = WriteFlag::NotOurs;
  if (read_superblock(fd, s)) {
    if (s[kFlags] == 0) {
      result = WriteFlag::Clear;
    } else {
      s[kFlags] = 0;
      // The end-of-file address too, as h5clear --increment sets it: a writer that died between
      // allocating space and rewriting the superblock left objects past the address it records,
      // which readers then refuse ("addr overflow"). It becomes at least the file's size.
      struct stat st;
      if (fstat(fd, &st) == 0) {
        std::uint64_t eoa = 0;
        for (int b = 7; b >= 0; --b)
          eoa = eoa << 8 | s[kEndOfFile + b];
        const auto size = static_cast<std::uint64_t>(st.st_size);
        if (size > eoa)
          for (int b = 0; b < 8; ++b)
            s[kEndOfFile + b] = static_cast<unsigned char>(size >> (8 * b));
      }
      const std::uint32_t sum = lookup3(s, kChecked);
      for (int b = 0; b < 4; ++b)
        s[kChecked + b] = static_cast<unsigned char>(sum >> (8 * b));
      const bool written =
          pwrite(fd, s, kSuperblock, 0) == static_cast<ssize_t>(kSuperblock) && fsync(fd) == 0;
      result = written ? WriteFlag::Cleared : WriteFlag::Unreadable;
    }
  }
  close(fd);
  return result;
}

bool marked_open_for_writing(const char* path) {
  const int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  unsigned char s[kSuperblock];
  const bool marked = read_superblock(fd, s) && s[kFlags] != 0;
  close(fd);
  return marked;
}

} // namespace perigran::h5
