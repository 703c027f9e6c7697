/* A full disk on demand, for the tests (LD_PRELOAD=enospc_shim.so): with HB_TEST_ENOSPC set to
 * NAME[:NAME...], a file whose name ends in one of the NAMEs is opened on /dev/full when it is opened
 * for writing (open, open64, fopen, fopen64), so every write to it fails with ENOSPC, and statvfs
 * reports no free space, as a disk that has filled up does. Deterministic, and needs no root. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>

static int matches(const char* path) {
  const char* names = getenv("HB_TEST_ENOSPC");
  if (!names || !path) return 0;
  const size_t n = strlen(path);
  for (const char* p = names; *p;) {
    const char* end = strchr(p, ':');
    const size_t k = end ? (size_t)(end - p) : strlen(p);
    if (k && k <= n && strncmp(path + n - k, p, k) == 0) return 1;
    if (!end) break;
    p = end + 1;
  }
  return 0;
}

static int shim_open(const char* sym, const char* path, int flags, mode_t mode) {
  int (*real)(const char*, int, ...) = (int (*)(const char*, int, ...))dlsym(RTLD_NEXT, sym);
  if ((flags & (O_WRONLY | O_RDWR)) && matches(path))
    return real("/dev/full", O_WRONLY | (flags & O_CLOEXEC));
  return real(path, flags, mode);
}
int open(const char* path, int flags, ...) {
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = (flags & (O_CREAT | O_TMPFILE)) ? va_arg(ap, mode_t) : 0;
  va_end(ap);
  return shim_open("open", path, flags, mode);
}
int open64(const char* path, int flags, ...) {
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = (flags & (O_CREAT | O_TMPFILE)) ? va_arg(ap, mode_t) : 0;
  va_end(ap);
  return shim_open("open64", path, flags, mode);
}
static FILE* shim_fopen(const char* sym, const char* path, const char* how) {
  FILE* (*real)(const char*, const char*) = (FILE * (*)(const char*, const char*)) dlsym(RTLD_NEXT, sym);
  if (strpbrk(how, "wa+") && matches(path)) return real("/dev/full", "w");
  return real(path, how);
}
FILE* fopen(const char* path, const char* how) { return shim_fopen("fopen", path, how); }
FILE* fopen64(const char* path, const char* how) { return shim_fopen("fopen64", path, how); }
static int shim_statvfs(const char* sym, const char* path, struct statvfs* v) {
  int (*real)(const char*, struct statvfs*) = (int (*)(const char*, struct statvfs*))dlsym(RTLD_NEXT, sym);
  const int r = real(path, v);
  if (r == 0 && getenv("HB_TEST_ENOSPC")) v->f_bavail = v->f_bfree = 0;
  return r;
}
int statvfs(const char* path, struct statvfs* v) { return shim_statvfs("statvfs", path, v); }
int statvfs64(const char* path, struct statvfs64* v) { /* The same layout on 64-bit Linux. */
  return shim_statvfs("statvfs64", path, (struct statvfs*)v);
}
