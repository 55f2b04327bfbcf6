/* Helpers shared by the libFuzzer targets and their plain replay driver.
 *
 * The targets use only the public C API, so that the same source links
 * against the instrumented core (libFuzzer build) and against the shared
 * library (replay build, any compiler). Every invariant violation aborts,
 * which libFuzzer reports as a crash and the replay test as a failure. */
#ifndef ROVER_FUZZ_COMMON_H
#define ROVER_FUZZ_COMMON_H

#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rover-mdp/rover.h"

#define FZ_FAIL(...)                                                                  \
    do {                                                                              \
        fprintf(stderr, "fuzz invariant violated at %s:%d: ", __FILE__, __LINE__);    \
        fprintf(stderr, __VA_ARGS__);                                                 \
        fputc('\n', stderr);                                                          \
        abort();                                                                      \
    } while (0)

#define FZ_CHECK(cond, ...)                 \
    do {                                    \
        if (!(cond)) FZ_FAIL(__VA_ARGS__);  \
    } while (0)

/* The status contract of docs/c-api.md: OK, or a documented negative code
 * (never ROVER_E_INTERNAL, which the library reserves for its own bugs) with
 * a non-empty rover_last_error(). */
static inline int fz_status(int rc, const char *call, int line) {
    if (rc == ROVER_OK) return rc;
    const char *msg = rover_last_error();
    if (rc == ROVER_E_INTERNAL) {
        fprintf(stderr, "line %d: %s returned ROVER_E_INTERNAL: %s\n", line, call, msg ? msg : "(null)");
        abort();
    }
    if (rc > 0 || strcmp(rover_status_name(rc), "ROVER_E_UNKNOWN") == 0) {
        fprintf(stderr, "line %d: %s returned the undocumented status %d\n", line, call, rc);
        abort();
    }
    if (!msg || !msg[0]) {
        fprintf(stderr, "line %d: %s returned %s with an empty rover_last_error()\n", line, call,
                rover_status_name(rc));
        abort();
    }
    return rc;
}

/* Clear the message first so that a stale one cannot satisfy the check. */
#define FZ_CALL(expr) (rover_clear_error(), fz_status((expr), #expr, __LINE__))

/* ---- a scratch directory on tmpfs, removed at exit ---------------------- */

static char fz_dir_path[256];

static inline void fz_rm_dir_contents(void) {
    if (!fz_dir_path[0]) return;
    DIR *d = opendir(fz_dir_path);
    if (!d) return;
    struct dirent *e;
    char p[512];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        snprintf(p, sizeof p, "%s/%s", fz_dir_path, e->d_name);
        if (unlink(p) != 0) rmdir(p);
    }
    closedir(d);
}

static inline void fz_rm_dir(void) {
    fz_rm_dir_contents();
    if (fz_dir_path[0]) rmdir(fz_dir_path);
}

static inline const char *fz_dir(void) {
    if (fz_dir_path[0]) return fz_dir_path;
    const char *bases[] = {"/dev/shm", getenv("TMPDIR"), "/tmp"};
    for (size_t i = 0; i < sizeof bases / sizeof bases[0]; ++i) {
        if (!bases[i] || !bases[i][0]) continue;
        snprintf(fz_dir_path, sizeof fz_dir_path, "%s/rover-fuzz-XXXXXX", bases[i]);
        if (mkdtemp(fz_dir_path)) {
            atexit(fz_rm_dir);
            return fz_dir_path;
        }
    }
    FZ_FAIL("cannot create a scratch directory");
}

/* Path of a file in the scratch directory (static buffer per slot). */
static inline const char *fz_path(int slot, const char *name) {
    static char buf[8][512];
    snprintf(buf[slot & 7], sizeof buf[0], "%s/%s", fz_dir(), name);
    return buf[slot & 7];
}

/* Put bytes where a loader taking a path can read them: a memfd opened
 * through /proc/self/fd (no file system traffic), or a scratch file when
 * memfd_create is unavailable. Returns the fd to close (or -1). */
static inline int fz_bytes_to_path(const uint8_t *data, size_t size, char *path, size_t cap) {
    int fd = -1;
#ifdef MFD_CLOEXEC
    fd = memfd_create("rover-fuzz-input", MFD_CLOEXEC);
#endif
    if (fd >= 0) {
        size_t off = 0;
        while (off < size) {
            ssize_t w = write(fd, data + off, size - off);
            if (w <= 0) FZ_FAIL("memfd write failed: %s", strerror(errno));
            off += (size_t)w;
        }
        snprintf(path, cap, "/proc/self/fd/%d", fd);
        return fd;
    }
    snprintf(path, cap, "%s", fz_path(7, "input.json"));
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) FZ_FAIL("cannot write %s", path);
    return -1;
}

/* Whole file into a malloc'd buffer; NULL if unreadable. */
static inline char *fz_read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = (char *)malloc(cap);
    size_t r;
    while ((r = fread(buf + n, 1, cap - n, f)) > 0) {
        n += r;
        if (n == cap) {
            cap *= 2;
            buf = (char *)realloc(buf, cap);
        }
    }
    fclose(f);
    *len = n;
    return buf;
}

static inline int fz_same_file(const char *a, const char *b) {
    size_t na = 0, nb = 0;
    char *x = fz_read_file(a, &na), *y = fz_read_file(b, &nb);
    int same = x && y && na == nb && memcmp(x, y, na) == 0;
    free(x);
    free(y);
    return same;
}

static inline int fz_same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

#endif /* ROVER_FUZZ_COMMON_H */
