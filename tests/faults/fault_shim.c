/* A fault injector for the reliability tests (tests/faults/, docs/reliability.md), preloaded with
 * LD_PRELOAD into a perigran process. It counts the calls that write to a regular file or rename
 * one (write, pwrite, writev, pwritev, fsync, fdatasync, rename, renameat) and makes the k-th
 * fail, and every later one (a full disk stays full, a failing device keeps failing):
 *   PERIGRAN_FAULT_AT=k       the 1-based index of the first call that fails (unset: none fail)
 *   PERIGRAN_FAULT=ENOSPC     fail with ENOSPC (the default), EIO, or KILL: raise SIGKILL instead,
 *                             inside the call, before it writes (a kill at that moment)
 *   PERIGRAN_FAULT_COUNT=FILE at exit, write how many such calls the process made (to size a
 *                             campaign)
 * Only the process that loaded it counts: a child it forks without exec (the run's guardian)
 * writes through untouched, so that what the guardian does after a fault is what it does after
 * a real one. Each exec'd child (an ensemble's runs) counts on its own. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static long fault_at = -1;
static int fault_errno = ENOSPC;
static int fault_kill = 0;
static long calls = 0;
static pid_t owner = 0;
static const char* count_file = NULL;

static void write_count(void) {
  if (count_file == NULL || getpid() != owner) return;
  FILE* f = fopen(count_file, "w");
  if (f) fprintf(f, "%ld\n", calls), fclose(f);
}

__attribute__((constructor)) static void init(void) {
  owner = getpid();
  const char* at = getenv("PERIGRAN_FAULT_AT");
  if (at && *at) fault_at = strtol(at, NULL, 10);
  const char* kind = getenv("PERIGRAN_FAULT");
  if (kind && strcmp(kind, "EIO") == 0) fault_errno = EIO;
  if (kind && strcmp(kind, "KILL") == 0) fault_kill = 1;
  count_file = getenv("PERIGRAN_FAULT_COUNT");
  if (count_file && *count_file) atexit(write_count);
}

/* Whether this call fails (errno set); kills the process in KILL mode. */
static int fails(int fd) {
  if (getpid() != owner) return 0;
  if (fd >= 0) {
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return 0; /* a terminal, a pipe */
  }
  ++calls;
  if (fault_at < 1 || calls < fault_at) return 0;
  if (fault_kill) {
    write_count();
    raise(SIGKILL);
  }
  errno = fault_errno;
  return 1;
}

/* The next definition of `name` (libc's), looked up once. */
#define REAL(name)                                                                                 \
  static __typeof__(&name) real_##name = NULL;                                                     \
  if (!real_##name) real_##name = (__typeof__(&name))dlsym(RTLD_NEXT, #name)

ssize_t write(int fd, const void* buf, size_t n) {
  REAL(write);
  return fails(fd) ? -1 : real_write(fd, buf, n);
}
ssize_t pwrite(int fd, const void* buf, size_t n, off_t at) {
  REAL(pwrite);
  return fails(fd) ? -1 : real_pwrite(fd, buf, n, at);
}
ssize_t pwrite64(int fd, const void* buf, size_t n, off_t at) {
  REAL(pwrite64);
  return fails(fd) ? -1 : real_pwrite64(fd, buf, n, at);
}
ssize_t writev(int fd, const struct iovec* v, int count) {
  REAL(writev);
  return fails(fd) ? -1 : real_writev(fd, v, count);
}
ssize_t pwritev(int fd, const struct iovec* v, int count, off_t at) {
  REAL(pwritev);
  return fails(fd) ? -1 : real_pwritev(fd, v, count, at);
}
int fsync(int fd) {
  REAL(fsync);
  return fails(fd) ? -1 : real_fsync(fd);
}
int fdatasync(int fd) {
  REAL(fdatasync);
  return fails(fd) ? -1 : real_fdatasync(fd);
}
int rename(const char* from, const char* to) {
  REAL(rename);
  return fails(-1) ? -1 : real_rename(from, to);
}
int renameat(int a, const char* from, int b, const char* to) {
  REAL(renameat);
  return fails(-1) ? -1 : real_renameat(a, from, b, to);
}
