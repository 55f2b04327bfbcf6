/* Plain replay driver: feeds every file of the given files or directories to
 * LLVMFuzzerTestOneInput(), in name order, once each. Linked with a fuzz
 * target's source instead of libFuzzer, it builds with any compiler, so that
 * every CI run replays the saved corpus and the regression inputs (CTest
 * label "fuzz-replay"). An invariant violation aborts the process.
 *
 *   replay_<target> [-q] PATH...     (a missing PATH is an error) */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif

#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int quiet;
static unsigned long replayed;

static int run_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: cannot open %s: %s\n", path, strerror(errno));
        return 1;
    }
    size_t cap = 1 << 16, n = 0, r;
    uint8_t *buf = (uint8_t *)malloc(cap);
    while ((r = fread(buf + n, 1, cap - n, f)) > 0) {
        n += r;
        if (n == cap) {
            cap *= 2;
            buf = (uint8_t *)realloc(buf, cap);
        }
    }
    fclose(f);
    /* An exact-size copy, so that a read past the end is caught by ASan. */
    uint8_t *exact = (uint8_t *)malloc(n ? n : 1);
    memcpy(exact, buf, n);
    free(buf);
    if (!quiet) fprintf(stderr, "replay: %s (%zu bytes)\n", path, n);
    LLVMFuzzerTestOneInput(exact, n);
    free(exact);
    ++replayed;
    return 0;
}

static int cmp_names(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static int run_path(const char *path) {
    struct stat st;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
        return 1;
    }
    if (!S_ISDIR(st.st_mode)) return run_file(path);
    DIR *d = opendir(path);
    if (!d) {
        fprintf(stderr, "replay: cannot list %s: %s\n", path, strerror(errno));
        return 1;
    }
    size_t cap = 64, n = 0;
    char **names = (char **)malloc(cap * sizeof *names);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;           /* ., .. and hidden files */
        if (strcmp(e->d_name, "README.md") == 0) continue;
        if (n == cap) names = (char **)realloc(names, (cap *= 2) * sizeof *names);
        names[n++] = strdup(e->d_name);
    }
    closedir(d);
    qsort(names, n, sizeof *names, cmp_names);
    int bad = 0;
    for (size_t i = 0; i < n; ++i) {
        char *full = (char *)malloc(strlen(path) + strlen(names[i]) + 2);
        sprintf(full, "%s/%s", path, names[i]);
        struct stat fs;
        if (stat(full, &fs) == 0 && S_ISREG(fs.st_mode)) bad |= run_file(full);
        free(full);
        free(names[i]);
    }
    free(names);
    return bad;
}

int main(int argc, char **argv) {
    int bad = 0, paths = 0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "-q") == 0) {
            quiet = 1;
            continue;
        }
        ++paths;
        bad |= run_path(argv[i]);
    }
    if (paths == 0) {
        fprintf(stderr, "usage: %s [-q] FILE-OR-DIRECTORY...\n", argv[0]);
        return 2;
    }
    printf("replayed %lu inputs from %d paths\n", replayed, paths);
    return bad;
}
