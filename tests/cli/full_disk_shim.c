/* LD_PRELOAD test helper for the run-level regression tests (tests/cli): a disk that fills up.
 *
 *   PRESSDEM_FULL_DIR=DIR      the folder whose files fill the "disk" (absolute path)
 *   PRESSDEM_FULL_AFTER=N      bytes the files under DIR may take, all writes of the process together:
 *                              a write(2), pwrite(2) or writev(2) past N writes what still fits and
 *                              then fails with ENOSPC, as does fsync(2)/fdatasync(2) once N is reached
 *   PRESSDEM_FULL_COUNT=FILE   at exit, writes the bytes written under DIR (to size a sweep of N)
 *   PRESSDEM_FULL_ONLY=NAME    only files of that name (e.g. checkpoint.bin.tmp) fill the disk, and
 *                              statvfs is left alone: a fault of that one file
 *
 * statvfs(3) of a path under DIR reports what is left of the N bytes as the free space, so that a
 * program that checks for room before it writes sees the same disk.
 *
 * Files elsewhere (stdout, stderr, /tmp) are not affected. Built without sanitizers so that it
 * preloads into any build of pressdem. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static unsigned long long written = 0;

static int path_under_dir(const char* target) {
  const char* dir = getenv("PRESSDEM_FULL_DIR");
  if (!dir || !dir[0]) return 0;
  const size_t m = strlen(dir);
  if (strncmp(target, dir, m) != 0 || (target[m] != '/' && target[m] != '\0')) return 0;
  const char* only = getenv("PRESSDEM_FULL_ONLY");
  const char* base = strrchr(target, '/');
  return !only || !only[0] || strcmp(base ? base + 1 : target, only) == 0;
}

static int under_dir(int fd) {
  char link[64], target[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n <= 0) return 0;
  target[n] = '\0';
  return path_under_dir(target);
}

static unsigned long long limit(void) {
  const char* after = getenv("PRESSDEM_FULL_AFTER");
  return after ? strtoull(after, NULL, 10) : ~0ull;
}

/* Bytes of a count-byte write to fd that still fit; -1 with errno ENOSPC when none does. */
static ssize_t room(int fd, size_t count) {
  if (!under_dir(fd) || count == 0) return (ssize_t)count;
  const unsigned long long max = limit();
  if (written >= max) {
    errno = ENOSPC;
    return -1;
  }
  return (ssize_t)(count < max - written ? count : max - written);
}

typedef ssize_t (*write_fn)(int, const void*, size_t);
typedef ssize_t (*pwrite_fn)(int, const void*, size_t, off_t);
typedef ssize_t (*writev_fn)(int, const struct iovec*, int);
typedef int (*sync_fn)(int);
typedef int (*statvfs_fn)(const char*, struct statvfs*);

/* The next definition of a libc function (POSIX: dlsym's result stored through a void pointer). */
#define REAL(name, type) \
  static type real_##name = NULL; \
  if (!real_##name) *(void**)(&real_##name) = dlsym(RTLD_NEXT, #name)

ssize_t write(int fd, const void* buf, size_t count) {
  REAL(write, write_fn);
  const ssize_t n = room(fd, count);
  if (n < 0) return -1;
  const ssize_t r = real_write(fd, buf, (size_t)n);
  if (r > 0 && under_dir(fd)) written += (unsigned long long)r;
  return r;
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  REAL(pwrite, pwrite_fn);
  const ssize_t n = room(fd, count);
  if (n < 0) return -1;
  const ssize_t r = real_pwrite(fd, buf, (size_t)n, offset);
  if (r > 0 && under_dir(fd)) written += (unsigned long long)r;
  return r;
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) { return pwrite(fd, buf, count, offset); }

ssize_t writev(int fd, const struct iovec* iov, int iovcnt) {
  REAL(writev, writev_fn);
  size_t total = 0;
  for (int k = 0; k < iovcnt; ++k) total += iov[k].iov_len;
  const ssize_t n = room(fd, total);
  if (n < 0) return -1;
  if ((size_t)n < total) { /* write the part that fits through write() */
    ssize_t done = 0;
    for (int k = 0; k < iovcnt && done < n; ++k) {
      const size_t part = iov[k].iov_len < (size_t)(n - done) ? iov[k].iov_len : (size_t)(n - done);
      const ssize_t r = write(fd, iov[k].iov_base, part);
      if (r <= 0) return done > 0 ? done : r;
      done += r;
    }
    return done;
  }
  const ssize_t r = real_writev(fd, iov, iovcnt);
  if (r > 0 && under_dir(fd)) written += (unsigned long long)r;
  return r;
}

static int sync_check(int fd) {
  if (under_dir(fd) && written >= limit()) {
    errno = ENOSPC;
    return -1;
  }
  return 0;
}

int fsync(int fd) {
  REAL(fsync, sync_fn);
  return sync_check(fd) != 0 ? -1 : real_fsync(fd);
}

int fdatasync(int fd) {
  REAL(fdatasync, sync_fn);
  return sync_check(fd) != 0 ? -1 : real_fdatasync(fd);
}

int statvfs(const char* path, struct statvfs* buf) {
  REAL(statvfs, statvfs_fn);
  const int r = real_statvfs(path, buf);
  char target[PATH_MAX];
  const char* only = getenv("PRESSDEM_FULL_ONLY");
  if (r != 0 || !getenv("PRESSDEM_FULL_AFTER") || (only && only[0]) || !realpath(path, target) ||
      !path_under_dir(target))
    return r;
  const unsigned long long max = limit(), left = written < max ? max - written : 0;
  buf->f_bavail = buf->f_bfree = left / buf->f_frsize;
  return r;
}

int statvfs64(const char* path, struct statvfs64* buf) { return statvfs(path, (struct statvfs*)buf); }

__attribute__((destructor)) static void report(void) {
  const char* count = getenv("PRESSDEM_FULL_COUNT");
  if (!count || !count[0]) return;
  FILE* f = fopen(count, "w");
  if (f) {
    fprintf(f, "%llu\n", written);
    fclose(f);
  }
}
