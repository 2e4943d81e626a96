/* The index file "<db>.<kind>.flann": FLANN's own file followed by our
 * 80-byte trailer.  The trailer ties the file to the database (its uid and
 * generation) and to the exact vectors (count, dimension, checksum), and
 * checksums FLANN's payload, so every byte is verified before FLANN parses
 * it: flann_load_index trusts its input and can crash on garbage
 * (db_index_internal.h). */
#include "db_index_internal.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#define TRAILER_SIZE 80
#define TRAILER_MAGIC "FCTFLANN"
#define TRAILER_FORMAT 1u

int fct_db_index_file(char *buf, size_t cap, const char *db_path, fct_desc_kind kind)
{
    const char *name = fct_desc_kind_name(kind);
    if (!name) return fct_error_set(FCT_ERR_INVALID, "unknown descriptor kind %d", (int)kind);
    if (!db_path || !*db_path) return fct_error_set(FCT_ERR_INVALID, "no database path given");
    int n = snprintf(buf, cap, "%s.%s.flann", db_path, name);
    if (n < 0 || (size_t)n >= cap) return fct_error_set(FCT_ERR_LIMIT, "path too long");
    return 0;
}

/* ---- trailer ----------------------------------------------------------- */

typedef struct trailer {
    uint32_t format, kind;
    uint64_t uid;
    int64_t generation;
    uint64_t n;
    uint32_t dim, trees;
    uint64_t data_hash, payload_size, payload_hash;
} trailer;

static void put64(unsigned char *p, uint64_t v)
{
    for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static void put32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static uint64_t get64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--) v = v << 8 | p[i];
    return v;
}
static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void trailer_encode(unsigned char b[TRAILER_SIZE], const trailer *t)
{
    memcpy(b, TRAILER_MAGIC, 8);
    put32(b + 8, t->format);
    put32(b + 12, t->kind);
    put64(b + 16, t->uid);
    put64(b + 24, (uint64_t)t->generation);
    put64(b + 32, t->n);
    put32(b + 40, t->dim);
    put32(b + 44, t->trees);
    put64(b + 48, t->data_hash);
    put64(b + 56, t->payload_size);
    put64(b + 64, t->payload_hash);
    put64(b + 72, fct_hash64(b, 72));
}

static int trailer_decode(trailer *t, const unsigned char b[TRAILER_SIZE])
{
    if (memcmp(b, TRAILER_MAGIC, 8) || get64(b + 72) != fct_hash64(b, 72)) return -1;
    t->format = get32(b + 8);
    t->kind = get32(b + 12);
    t->uid = get64(b + 16);
    t->generation = (int64_t)get64(b + 24);
    t->n = get64(b + 32);
    t->dim = get32(b + 40);
    t->trees = get32(b + 44);
    t->data_hash = get64(b + 48);
    t->payload_size = get64(b + 56);
    t->payload_hash = get64(b + 64);
    return 0;
}

static uint64_t vectors_hash(const fct_db_vectors *v)
{
    uint64_t a = fct_hash64(v->data, v->n * v->dim * sizeof(float));
    uint64_t b = fct_hash64(v->ids, v->n * sizeof *v->ids);
    return a ^ (b << 1 | b >> 63);
}

/* ---- save, load, state --------------------------------------------------- */

/* Hash a whole file region through mmap (0 on failure, *ok cleared). */
static uint64_t hash_fd(int fd, uint64_t size, int *ok)
{
    *ok = 0;
    if (size == 0) {
        *ok = 1;
        return fct_hash64("", 0);
    }
    void *p = mmap(NULL, (size_t)size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) return 0;
    uint64_t h = fct_hash64(p, (size_t)size);
    munmap(p, (size_t)size);
    *ok = 1;
    return h;
}

/* The folder of `file` into dir: "." for a bare name, "/" for one at the
 * root. */
static void file_dir(const char *file, char *dir, size_t cap)
{
    const char *slash = strrchr(file, '/');
    if (!slash) snprintf(dir, cap, ".");
    else snprintf(dir, cap, "%.*s", (int)(slash - file + (slash == file)), file);
}

/* Remove "<file>.tmp.<pid>" left by processes killed while saving (each
 * as large as the index) whose pid no longer runs.  A pid reused since is
 * taken as running: the file stays, never a live writer's.  One directory
 * scan per save, which rebuilds the whole forest anyway. */
static void sweep_dead_tmp(const char *file)
{
    const char *slash = strrchr(file, '/');
    const char *base = slash ? slash + 1 : file;
    char dir[4200];
    file_dir(file, dir, sizeof dir);
    size_t nb = strlen(base);
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *n = e->d_name;
        if (strncmp(n, base, nb) || strncmp(n + nb, ".tmp.", 5)) continue;
        char *end;
        errno = 0;
        long pid = strtol(n + nb + 5, &end, 10);
        if (*end || errno || pid <= 0 || pid == (long)getpid()) continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
        char path[4600];
        snprintf(path, sizeof path, "%s/%s", dir, n);
        unlink(path);
    }
    closedir(d);
}

/* Write FLANN's file to a temporary name, append the trailer, fsync and
 * rename over the final name: readers see the old file or the new one. */
int fcti_index_file_save(fct_db_index *ix, fct_db *db, const char *file)
{
    sweep_dead_tmp(file);
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", file, (long)getpid());
    int st = 0, fd = -1;
    if (fcti_fl.save_index(ix->fl, tmp) != 0) {
        st = fct_error_set(FCT_ERR_INDEX, "cannot write index file '%s'", tmp);
        goto done;
    }
    fd = open(tmp, O_RDWR);
    struct stat sb;
    if (fd < 0 || fstat(fd, &sb) != 0) {
        st = fct_error_set(FCT_ERR_IO, "cannot reopen '%s': %s", tmp, strerror(errno));
        goto done;
    }
    int ok;
    trailer t = {TRAILER_FORMAT,
                 (uint32_t)ix->v->kind,
                 db->uid,
                 ix->v->generation,
                 ix->v->n,
                 ix->v->dim,
                 (uint32_t)ix->fp.trees,
                 vectors_hash(ix->v),
                 (uint64_t)sb.st_size,
                 hash_fd(fd, (uint64_t)sb.st_size, &ok)};
    unsigned char b[TRAILER_SIZE];
    trailer_encode(b, &t);
    if (!ok || pwrite(fd, b, TRAILER_SIZE, sb.st_size) != TRAILER_SIZE || fsync(fd) != 0) {
        st = fct_error_set(FCT_ERR_IO, "cannot write index file '%s': %s", tmp, strerror(errno));
        goto done;
    }
    close(fd);
    fd = -1;
    if (rename(tmp, file) != 0)
        st =
            fct_error_set(FCT_ERR_IO, "cannot rename '%s' to '%s': %s", tmp, file, strerror(errno));
done:
    if (fd >= 0) close(fd);
    if (st) unlink(tmp);
    return st;
}

/* Check the trailer of the open file fd against `want` (format, kind, uid,
 * generation, count, dimension) and its payload against the trailer's size
 * and checksum.  0 when all match; else 1 with the reason in why, or 2 when
 * the trailer is sound but describes another state of this database (stale;
 * its payload is then not read). */
static int trailer_check(trailer *t, int fd, const trailer *want, char *why, size_t cap)
{
    struct stat sb;
    unsigned char b[TRAILER_SIZE];
    int ok;
    if (fstat(fd, &sb) != 0 || sb.st_size < TRAILER_SIZE ||
        pread(fd, b, TRAILER_SIZE, sb.st_size - TRAILER_SIZE) != TRAILER_SIZE ||
        trailer_decode(t, b) != 0) {
        snprintf(why, cap, "has no valid trailer (truncated or corrupt)");
        return 1;
    }
    if (t->format != want->format) {
        snprintf(why, cap, "has format %u, not %u", t->format, want->format);
        return 1;
    }
    if (t->uid != want->uid) {
        snprintf(why, cap, "belongs to another database");
        return 1;
    }
    if (t->kind != want->kind) { /* a copy or rename, never out of date */
        const char *k = fct_desc_kind_name((fct_desc_kind)t->kind);
        snprintf(why, cap, "is the index of kind %s, not %s", k ? k : "unknown",
                 fct_desc_kind_name((fct_desc_kind)want->kind));
        return 1;
    }
    if (t->payload_size + TRAILER_SIZE != (uint64_t)sb.st_size) {
        snprintf(why, cap, "has the wrong size (truncated or extended)");
        return 1;
    }
    /* Stale before the checksum: a file of another state is rebuilt
     * whatever its bytes hold, so reading it all to say so is waste. */
    if (t->generation != want->generation || t->n != want->n || t->dim != want->dim) {
        snprintf(why, cap,
                 "is stale (generation %lld, %llu vectors; the database is at %lld, "
                 "%llu vectors)",
                 (long long)t->generation, (unsigned long long)t->n, (long long)want->generation,
                 (unsigned long long)want->n);
        return 2;
    }
    if (hash_fd(fd, t->payload_size, &ok) != t->payload_hash || !ok) {
        snprintf(why, cap, "is corrupt (checksum mismatch)");
        return 1;
    }
    return 0;
}

/* Verify the file against the vectors and load it.  Returns 0 when loaded;
 * otherwise 1 with the reason in why. */
int fcti_index_file_load(fct_db_index *ix, fct_db *db, const char *file, char *why, size_t cap)
{
    int fd = open(file, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(why, cap, "%s", errno == ENOENT ? "is missing" : strerror(errno));
        return 1;
    }
    int r = 1;
    trailer t, want = {TRAILER_FORMAT,
                       (uint32_t)ix->v->kind,
                       db->uid,
                       ix->v->generation,
                       ix->v->n,
                       ix->v->dim,
                       0,
                       0,
                       0,
                       0};
    if (trailer_check(&t, fd, &want, why, cap)) goto done;
    if (t.trees != (uint32_t)ix->fp.trees) {
        snprintf(why, cap, "has %u trees, %d wanted", t.trees, ix->fp.trees);
        goto done;
    }
    if (t.data_hash != vectors_hash(ix->v)) {
        snprintf(why, cap, "was built from other vectors");
        goto done;
    }
    /* Load the very file just verified, even if it is renamed over now. */
    char fdpath[64];
    snprintf(fdpath, sizeof fdpath, "/proc/self/fd/%d", fd);
    ix->fl = fcti_fl.load_index(access(fdpath, R_OK) == 0 ? fdpath : (char *)file, ix->v->data,
                                (int)ix->v->n, (int)ix->v->dim);
    if (!ix->fl) {
        snprintf(why, cap, "could not be read by FLANN");
        goto done;
    }
    r = 0;
done:
    close(fd);
    return r;
}

int fct_db_index_file_state(fct_db_file_state *state, char *why, size_t cap, fct_db *db,
                            fct_desc_kind kind)
{
    char file[4200], buf[256];
    *state = FCT_DB_FILE_MISSING;
    if (!why || !cap) why = buf, cap = sizeof buf;
    why[0] = '\0';
    int st = fct_db_index_file(file, sizeof file, db->path, kind);
    if (st) return st;
    trailer t, want = {TRAILER_FORMAT, (uint32_t)kind, db->uid, 0, 0, 0, 0, 0, 0, 0};
    fct_desc_params p;
    int64_t n = 0;
    if ((st = fct_db_params_get(&p, db)) == 0) want.dim = fct_desc_dim(kind, &p);
    else if (st != FCT_ERR_NOTFOUND) /* nothing indexed yet: no vectors */ return st;
    if ((st = fct_db_generation(&want.generation, db)) || (st = fcti_vectors_count(&n, db, kind)))
        return st;
    want.n = (uint64_t)n;
    int fd = open(file, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) return 0;
        snprintf(why, cap, "cannot be read: %s", strerror(errno));
        *state = FCT_DB_FILE_BAD;
        return 0;
    }
    int r = trailer_check(&t, fd, &want, why, cap);
    close(fd);
    *state = r == 0 ? FCT_DB_FILE_CURRENT : r == 2 ? FCT_DB_FILE_STALE : FCT_DB_FILE_BAD;
    return 0;
}

int fcti_index_dir_writable(const char *file)
{
    char dir[4200];
    file_dir(file, dir, sizeof dir);
    return access(dir, W_OK) == 0;
}
