/* Reading mesh files: format from the extension or the content, whole-file
 * input (mapped when it is a regular file, read when it is a pipe), and the
 * "cannot read 'NAME': ..." prefix on every reader message. */
#include "io_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

const char *fct_format_name(fct_format f)
{
    switch (f) {
    case FCT_FMT_OFF: return "off";
    case FCT_FMT_PLY: return "ply";
    case FCT_FMT_OBJ: return "obj";
    case FCT_FMT_STL: return "stl";
    default: return "auto";
    }
}

fct_format fct_format_from_path(const char *path)
{
    if (!path) return FCT_FMT_AUTO;
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(slash ? slash + 1 : path, '.');
    if (!dot) return FCT_FMT_AUTO;
    dot++;
    if (!strcasecmp(dot, "off")) return FCT_FMT_OFF;
    if (!strcasecmp(dot, "ply")) return FCT_FMT_PLY;
    if (!strcasecmp(dot, "obj")) return FCT_FMT_OBJ;
    if (!strcasecmp(dot, "stl")) return FCT_FMT_STL;
    return FCT_FMT_AUTO;
}

static int word_is(const char *p, const char *e, const char *w)
{
    size_t n = strlen(w);
    if ((size_t)(e - p) < n || memcmp(p, w, n)) return 0;
    return (size_t)(e - p) == n || p[n] == ' ' || p[n] == '\t' || p[n] == '\r' || p[n] == '\n';
}

/* [ST][C][N][4][n]OFF, the Geomview header family. */
static int is_off_header(const char *p, const char *e)
{
    if (e - p >= 2 && p[0] == 'S' && p[1] == 'T') p += 2;
    if (p < e && *p == 'C') p++;
    if (p < e && *p == 'N') p++;
    if (p < e && *p == '4') p++;
    if (p < e && *p == 'n') p++;
    return word_is(p, e, "OFF");
}

fct_format fct_format_sniff(const void *data, size_t size)
{
    const char *d = data, *e = d + size;
    const char *p = d;
    if (size >= 3 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
        (unsigned char)p[2] == 0xBF)
        p += 3;
    if (e - p >= 4 && !memcmp(p, "ply", 3) && (p[3] == '\n' || p[3] == '\r')) return FCT_FMT_PLY;
    if (size >= 84) {
        uint32_t n;
        memcpy(&n, d + 80, 4); /* little-endian on every platform we build for */
        if ((uint64_t)n * 50 + 84 == size) return FCT_FMT_STL;
    }
    /* Text: look at the first statement that is not a comment. */
    for (int lines = 0; lines < 1000 && p < e; lines++) {
        while (p < e && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) p++;
        if (p >= e) break;
        if (*p == '#') {
            while (p < e && *p != '\n') p++;
            continue;
        }
        if (is_off_header(p, e)) return FCT_FMT_OFF;
        if (word_is(p, e, "solid")) return FCT_FMT_STL;
        static const char *const obj_words[] = {"v", "vt", "vn", "vp", "f",      "o",
                                                "g", "s",  "l",  "p",  "mtllib", "usemtl"};
        for (size_t i = 0; i < sizeof obj_words / sizeof obj_words[0]; i++)
            if (word_is(p, e, obj_words[i])) return FCT_FMT_OBJ;
        break;
    }
    return FCT_FMT_AUTO;
}

/* ---- dropping parsed pages of a mapped file ------------------------------ */

typedef struct io_map {
    const char *base;
    size_t size, released;
} io_map;

static _Thread_local io_map tl_map;

#define RELEASE_STEP ((size_t)8 << 20)

void fcti_io_progress(const char *p)
{
    io_map *m = &tl_map;
    if (!m->base || p < m->base || p > m->base + m->size) return;
    size_t at = (size_t)(p - m->base);
    if (at < m->released + 2 * RELEASE_STEP) return;
    size_t page = (size_t)sysconf(_SC_PAGESIZE);
    size_t upto = (at - RELEASE_STEP) / page * page; /* keep a margin behind p */
    if (upto > m->released) {
        madvise((void *)(m->base + m->released), upto - m->released, MADV_DONTNEED);
        m->released = upto;
    }
}

/* ---- dispatch ------------------------------------------------------------ */

int fct_mesh_read_memory(fct_mesh **out, const void *data, size_t size, fct_format fmt,
                         const char *name)
{
    fct_mesh *m = NULL;
    int rc;
    const char *nm = name ? name : "<memory>";
    char prefix[1200];
    snprintf(prefix, sizeof prefix, "cannot read '%s'", nm);
    if (out) *out = NULL;
    if (!out || (!data && size)) return fct_error_set(FCT_ERR_INVALID, "%s: no input", prefix);
    if (size == 0) return fct_error_set(FCT_ERR_EMPTY, "%s: empty file", prefix);
    if (size > (size_t)UINT32_MAX * 64)
        return fct_error_set(FCT_ERR_LIMIT, "%s: file too large (%zu bytes)", prefix, size);
    if (fmt == FCT_FMT_AUTO) {
        fct_format ext = fct_format_from_path(name), sn = fct_format_sniff(data, size);
        /* Trust the content when it is recognised: extensions lie more often
         * (a binary STL saved as .off, an OBJ without extension). */
        fmt = sn != FCT_FMT_AUTO ? sn : ext;
        if (fmt == FCT_FMT_AUTO)
            return fct_error_set(FCT_ERR_UNSUPPORTED,
                                 "%s: unknown format (not OFF, PLY, OBJ or STL)", prefix);
    }
    switch (fmt) {
    case FCT_FMT_OFF: rc = fcti_read_off(&m, data, size); break;
    case FCT_FMT_PLY: rc = fcti_read_ply(&m, data, size); break;
    case FCT_FMT_OBJ: rc = fcti_read_obj(&m, data, size); break;
    case FCT_FMT_STL: rc = fcti_read_stl(&m, data, size); break;
    default: rc = fct_error_set(FCT_ERR_INVALID, "unknown format %d", (int)fmt); break;
    }
    if (!rc && m->n_faces == 0) {
        rc = fct_error_set(FCT_ERR_EMPTY, "%u vertices but no faces", m->n_vertices);
    }
    /* The readers refused each coordinate out of range; the extent is the
     * whole mesh's. */
    if (!rc) rc = fcti_check_extent(m->positions, m->n_vertices);
    if (rc) {
        fct_mesh_free(m);
        return fct_error_prefix(rc, prefix);
    }
    *out = m;
    return FCT_OK;
}

/* Read a stream to its end into one malloc'ed buffer. */
static int slurp(int fd, char **buf, size_t *size, const char *nm)
{
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    if (!b) return fct_error_set(FCT_ERR_NOMEM, "cannot read '%s': out of memory", nm);
    for (;;) {
        if (n == cap) {
            if (cap > SIZE_MAX / 2) {
                free(b);
                return fct_error_set(FCT_ERR_LIMIT, "cannot read '%s': input too large", nm);
            }
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                return fct_error_set(FCT_ERR_NOMEM, "cannot read '%s': out of memory", nm);
            }
            b = nb;
            cap *= 2;
        }
        ssize_t r = read(fd, b + n, cap - n);
        if (r < 0) {
            if (errno == EINTR) continue;
            int e = errno;
            free(b);
            return fct_error_set(FCT_ERR_IO, "cannot read '%s': %s", nm, strerror(e));
        }
        if (r == 0) break;
        n += (size_t)r;
    }
    *buf = b;
    *size = n;
    return FCT_OK;
}

int fct_mesh_read(fct_mesh **out, const char *path, fct_format fmt)
{
    if (out) *out = NULL;
    if (!out || !path) return fct_error_set(FCT_ERR_INVALID, "cannot read: no path given");
    int rc, fd;
    const char *nm = path;
    char *buf = NULL;
    size_t size = 0;
    if (!strcmp(path, "-")) {
        nm = "<stdin>";
        rc = slurp(STDIN_FILENO, &buf, &size, nm);
        if (rc) return rc;
        rc = fct_mesh_read_memory(out, buf, size, fmt, nm);
        free(buf);
        return rc;
    }
    fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return fct_error_set(FCT_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return fct_error_set(FCT_ERR_IO, "cannot read '%s': %s", path, strerror(e));
    }
    if (S_ISDIR(st.st_mode)) {
        close(fd);
        return fct_error_set(FCT_ERR_IO, "cannot read '%s': is a directory", path);
    }
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) || S_ISSOCK(st.st_mode)) {
        /* /dev/zero would be read until memory runs out */
        close(fd);
        return fct_error_set(FCT_ERR_IO, "cannot read '%s': is a device, not a file", path);
    }
    if (S_ISREG(st.st_mode) && st.st_size > 0) {
        size = (size_t)st.st_size;
        void *map = mmap(NULL, size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (map != MAP_FAILED) {
            close(fd);
            madvise(map, size, MADV_SEQUENTIAL);
            tl_map.base = map;
            tl_map.size = size;
            tl_map.released = 0;
            rc = fct_mesh_read_memory(out, map, size, fmt, path);
            tl_map.base = NULL;
            munmap(map, size);
            return rc;
        }
    }
    rc = slurp(fd, &buf, &size, nm);
    close(fd);
    if (rc) return rc;
    rc = fct_mesh_read_memory(out, buf, size, fmt, path);
    free(buf);
    return rc;
}
