/* Mesh writers: OFF, OBJ, PLY (ascii, binary little/big endian) and STL.
 *
 * The input faces (n-gons) are written, not the triangulation (STL excepted:
 * it only knows triangles).  ASCII coordinates use the shortest of %.15g,
 * %.16g and %.17g that reads back to the same double (fct_format_double),
 * so a round trip is bit-exact; binary PLY stores float64.  Binary STL stores float32 (its
 * format), so it is exact only for coordinates that are floats already. */
#include "engine_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Copy a string literal without its NUL; returns the end.  (sprintf of a
 * literal made GCC's truncation analysis see a possible NULL at -O3.) */
static char *put_lit(char *p, const char *lit)
{
    size_t n = strlen(lit);
    memcpy(p, lit, n);
    return p + n;
}

static char *put_u32(char *p, uint32_t v)
{
    char tmp[12];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    while (n) *p++ = tmp[--n];
    return p;
}

static char *put_xyz(char *p, const double *x, char sep)
{
    for (int k = 0; k < 3; k++) {
        if (k) *p++ = sep;
        p += fct_format_double(p, x[k]);
    }
    return p;
}

typedef struct wctx {
    const fct_mesh *m;
    FILE *fp;
    int colors;
    uint32_t max_face;
} wctx;

static void write_off(const wctx *w)
{
    const fct_mesh *m = w->m;
    char line[256];
    fprintf(w->fp, "%s\n%u %u 0\n", "OFF", m->n_vertices, m->n_faces);
    for (uint32_t v = 0; v < m->n_vertices; v++) {
        char *p = put_xyz(line, m->positions + 3 * (size_t)v, ' ');
        *p++ = '\n';
        fwrite(line, 1, (size_t)(p - line), w->fp);
    }
    for (uint32_t f = 0; f < m->n_faces; f++) {
        uint32_t n = fct_mesh_face_size(m, f);
        const uint32_t *iv = fct_mesh_face_verts(m, f);
        char *p = put_u32(line, n);
        for (uint32_t i = 0; i < n; i++) {
            *p++ = ' ';
            p = put_u32(p, iv[i]);
            if (p - line > 200) {
                fwrite(line, 1, (size_t)(p - line), w->fp);
                p = line;
            }
        }
        if (w->colors)
            for (int k = 0; k < 4; k++) {
                *p++ = ' ';
                p = put_u32(p, m->face_colors[4 * (size_t)f + k]);
            }
        *p++ = '\n';
        fwrite(line, 1, (size_t)(p - line), w->fp);
    }
}

static void write_obj(const wctx *w)
{
    const fct_mesh *m = w->m;
    char line[256];
    fputs("# written by facetdb\n", w->fp);
    for (uint32_t v = 0; v < m->n_vertices; v++) {
        char *p = line;
        *p++ = 'v';
        *p++ = ' ';
        p = put_xyz(p, m->positions + 3 * (size_t)v, ' ');
        *p++ = '\n';
        fwrite(line, 1, (size_t)(p - line), w->fp);
    }
    for (uint32_t f = 0; f < m->n_faces; f++) {
        uint32_t n = fct_mesh_face_size(m, f);
        const uint32_t *iv = fct_mesh_face_verts(m, f);
        char *p = line;
        *p++ = 'f';
        for (uint32_t i = 0; i < n; i++) {
            *p++ = ' ';
            p = put_u32(p, iv[i] + 1);
            if (p - line > 200) {
                fwrite(line, 1, (size_t)(p - line), w->fp);
                p = line;
            }
        }
        *p++ = '\n';
        fwrite(line, 1, (size_t)(p - line), w->fp);
    }
}

static void put_be_le(FILE *fp, const void *src, size_t size, int swap)
{
    unsigned char b[8];
    memcpy(b, src, size);
    if (swap)
        for (size_t i = 0; i < size / 2; i++) {
            unsigned char t = b[i];
            b[i] = b[size - 1 - i];
            b[size - 1 - i] = t;
        }
    fwrite(b, 1, size, fp);
}

static void write_ply(const wctx *w, int binary, int big)
{
    const fct_mesh *m = w->m;
    FILE *fp = w->fp;
    int wide_count = w->max_face > 255;
    int swap = binary && (big != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__));
    fprintf(fp, "ply\nformat %s 1.0\ncomment written by facetdb\n",
            !binary ? "ascii"
            : big   ? "binary_big_endian"
                    : "binary_little_endian");
    fprintf(fp, "element vertex %u\nproperty double x\nproperty double y\nproperty double z\n",
            m->n_vertices);
    fprintf(fp, "element face %u\nproperty list %s %s vertex_indices\n", m->n_faces,
            wide_count ? "uint" : "uchar", m->n_vertices > INT32_MAX ? "uint" : "int");
    if (w->colors)
        fputs(
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n",
            fp);
    fputs("end_header\n", fp);
    char line[256];
    for (uint32_t v = 0; v < m->n_vertices; v++) {
        const double *x = m->positions + 3 * (size_t)v;
        if (binary) {
            for (int k = 0; k < 3; k++) put_be_le(fp, x + k, 8, swap);
            continue;
        }
        char *p = put_xyz(line, x, ' ');
        *p++ = '\n';
        fwrite(line, 1, (size_t)(p - line), fp);
    }
    for (uint32_t f = 0; f < m->n_faces; f++) {
        uint32_t n = fct_mesh_face_size(m, f);
        const uint32_t *iv = fct_mesh_face_verts(m, f);
        const uint8_t *c = w->colors ? m->face_colors + 4 * (size_t)f : NULL;
        if (binary) {
            if (wide_count) put_be_le(fp, &n, 4, swap);
            else fputc((int)n, fp);
            if (!swap) fwrite(iv, sizeof *iv, n, fp);
            else
                for (uint32_t i = 0; i < n; i++) put_be_le(fp, iv + i, 4, 1);
            if (c) fwrite(c, 1, 4, fp);
            continue;
        }
        char *p = put_u32(line, n);
        for (uint32_t i = 0; i < n; i++) {
            *p++ = ' ';
            p = put_u32(p, iv[i]);
            if (p - line > 200) {
                fwrite(line, 1, (size_t)(p - line), fp);
                p = line;
            }
        }
        for (int k = 0; c && k < 4; k++) {
            *p++ = ' ';
            p = put_u32(p, c[k]);
        }
        *p++ = '\n';
        fwrite(line, 1, (size_t)(p - line), fp);
    }
}

static void tri_normal(const fct_mesh *m, uint32_t t, double n[3])
{
    const double *a = m->positions + 3 * (size_t)m->triangles[3 * (size_t)t];
    const double *b = m->positions + 3 * (size_t)m->triangles[3 * (size_t)t + 1];
    const double *c = m->positions + 3 * (size_t)m->triangles[3 * (size_t)t + 2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    double l = fcti_norm3(n);
    for (int k = 0; k < 3; k++) n[k] = l > 0 ? n[k] / l : 0;
}

static void write_stl(const wctx *w, int binary)
{
    const fct_mesh *m = w->m;
    FILE *fp = w->fp;
    if (binary) {
        char header[80];
        memset(header, 0, sizeof header);
        memcpy(header, "binary STL written by facetdb", 29);
        fwrite(header, 1, 80, fp);
        uint32_t n = m->n_triangles;
        put_be_le(fp, &n, 4, __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__);
        for (uint32_t t = 0; t < m->n_triangles; t++) {
            unsigned char rec[50];
            double nn[3];
            float f[12];
            tri_normal(m, t, nn);
            for (int k = 0; k < 3; k++) f[k] = (float)nn[k];
            for (int j = 0; j < 3; j++)
                for (int k = 0; k < 3; k++)
                    f[3 + 3 * j + k] =
                        (float)m->positions[3 * (size_t)m->triangles[3 * (size_t)t + j] + k];
            memcpy(rec, f, 48);
            rec[48] = rec[49] = 0;
            fwrite(rec, 1, 50, fp);
        }
        return;
    }
    char line[256];
    fputs("solid facetdb\n", fp);
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        double nn[3];
        tri_normal(m, t, nn);
        char *p = put_lit(line, "facet normal ");
        p = put_xyz(p, nn, ' ');
        p = put_lit(p, "\n outer loop\n");
        fwrite(line, 1, (size_t)(p - line), fp);
        for (int j = 0; j < 3; j++) {
            p = put_lit(line, "  vertex ");
            p = put_xyz(p, m->positions + 3 * (size_t)m->triangles[3 * (size_t)t + j], ' ');
            *p++ = '\n';
            fwrite(line, 1, (size_t)(p - line), fp);
        }
        fputs(" endloop\nendfacet\n", fp);
    }
    fputs("endsolid facetdb\n", fp);
}

/* STL holds triangles only: a faces-only mesh (FCT_POLYMESH_NGONS) has none
 * to give it. */
static int stl_refused(const fct_mesh *m, fct_format fmt, const char *nm)
{
    if (fmt != FCT_FMT_STL || m->n_triangles || m->n_faces <= m->n_dropped_faces) return 0;
    return fct_error_set(FCT_ERR_INVALID,
                         "cannot write '%s': STL needs triangles and this mesh has only polygon "
                         "faces (FCT_POLYMESH_NGONS)",
                         nm);
}

/* Binary STL stores floats: refuse a coordinate beyond their range, and a
 * mesh so small that all of it would fall among float's subnormals (every
 * coordinate below FLT_MIN, 2^-126: their fixed step of 2^-149 is then
 * coarser than 24 bits of the largest one, and small meshes collapse).
 * While the largest coordinate is a normal float, smaller ones lose only
 * what float's precision at the mesh's size loses anyway. */
static int float_refused(const fct_mesh *m, fct_format fmt, int binary, const char *nm)
{
    if (fmt != FCT_FMT_STL || !binary) return 0;
    double mx = 0;
    for (size_t i = 0; i < 3 * (size_t)m->n_vertices; i++) {
        double x = fabs(m->positions[i]);
        if (x > 3.4028234663852886e38)
            return fct_error_set(
                FCT_ERR_INVALID,
                "cannot write '%s': coordinate %g is beyond binary STL's float range", nm,
                m->positions[i]);
        mx = x > mx ? x : mx;
    }
    if (mx > 0 && mx < 0x1p-126)
        return fct_error_set(FCT_ERR_INVALID,
                             "cannot write '%s': the coordinates (at most %g) are below the "
                             "normal range of binary STL's floats (%g); scale the mesh up or "
                             "write another format",
                             nm, mx, 0x1p-126);
    return 0;
}

/* fct_mesh_write_file; `checked`: the caller has run the refusals. */
static int write_stream(const fct_mesh *m, FILE *fp, const char *name,
                        const fct_mesh_write_opts *opts, int checked)
{
    const char *nm = name ? name : "<stream>";
    if (!m || !fp)
        return fct_error_set(FCT_ERR_INVALID, "cannot write '%s': no mesh or stream", nm);
    fct_format fmt = opts ? opts->format : FCT_FMT_AUTO;
    if (fmt == FCT_FMT_AUTO) fmt = fct_format_from_path(name);
    if (fmt == FCT_FMT_AUTO) fmt = FCT_FMT_OFF;
    int rc = checked ? 0 : stl_refused(m, fmt, nm);
    if (rc) return rc;
    wctx w = {m, fp, (opts ? opts->colors : 1) && m->face_colors, 0};
    for (uint32_t f = 0; f < m->n_faces; f++) {
        uint32_t n = fct_mesh_face_size(m, f);
        if (n > w.max_face) w.max_face = n;
    }
    if (!checked && (rc = float_refused(m, fmt, opts && opts->binary, nm))) return rc;
    switch (fmt) {
    case FCT_FMT_OFF: write_off(&w); break;
    case FCT_FMT_OBJ: write_obj(&w); break;
    case FCT_FMT_PLY: write_ply(&w, opts && opts->binary, opts && opts->big_endian); break;
    case FCT_FMT_STL: write_stl(&w, opts && opts->binary); break;
    default: return fct_error_set(FCT_ERR_INVALID, "cannot write '%s': unknown format", nm);
    }
    if (fflush(fp) != 0 || ferror(fp))
        return fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", nm,
                             strerror(errno ? errno : EIO));
    return FCT_OK;
}

int fct_mesh_write_file(FILE *fp, const char *name, const fct_mesh *m,
                        const fct_mesh_write_opts *opts)
{
    return write_stream(m, fp, name, opts, 0);
}

/* Where the bytes go.  A regular file (or a new one) is written to a
 * temporary file beside it, named into *tmp, that replaces it (*dest: the
 * file itself, not a symbolic link to it) only once complete, so a failed
 * write leaves what was there before.  Anything else (a device, a FIFO, a
 * file with other hard links) is written in place and never removed: *tmp
 * is then empty.  Both buffers hold cap bytes. */
static int open_target(const char *path, char *tmp, char *dest, size_t cap, FILE **fp)
{
    static atomic_uint serial;
    struct stat st;
    tmp[0] = '\0';
    int ok = snprintf(dest, cap, "%s", path) < (int)cap;
    if (ok && lstat(path, &st) == 0 && S_ISLNK(st.st_mode)) {
        char *r = realpath(path, NULL);
        ok = r && strlen(r) < cap;
        if (ok) strcpy(dest, r);
        free(r);
    }
    int exists = ok && stat(dest, &st) == 0;
    if (!ok || (exists && (!S_ISREG(st.st_mode) || st.st_nlink > 1))) {
        *fp = fopen(path, "wb");
        return *fp ? 0 : fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    }
    for (int attempt = 0; attempt < 100; attempt++) {
        int n = snprintf(tmp, cap, "%s.tmp-%ld-%u", dest, (long)getpid(),
                         atomic_fetch_add(&serial, 1u));
        if (n < 0 || (size_t)n >= cap) break;
        int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno == EEXIST) continue;
        if (fd < 0 && exists && (errno == EACCES || errno == EPERM)) {
            /* A writable file in a folder we may not add to: in place. */
            tmp[0] = '\0';
            if ((*fp = fopen(path, "wb"))) return 0;
            return fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
        }
        int e = errno;
        if (fd >= 0 && exists) (void)fchmod(fd, st.st_mode & 07777); /* keep its mode */
        if (fd >= 0 && (*fp = fdopen(fd, "wb"))) return 0;
        if (fd >= 0) {
            e = errno;
            close(fd);
            unlink(tmp);
        }
        tmp[0] = '\0';
        return fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(e));
    }
    tmp[0] = '\0';
    return fct_error_set(FCT_ERR_IO, "cannot write '%s': no temporary name beside it", path);
}

int fct_mesh_write(const char *path, const fct_mesh *m, const fct_mesh_write_opts *opts)
{
    if (!path) return fct_error_set(FCT_ERR_INVALID, "cannot write: no path given");
    fct_mesh_write_opts o = {FCT_FMT_AUTO, 0, 0, 1};
    if (opts) o = *opts;
    if (o.format == FCT_FMT_AUTO) o.format = fct_format_from_path(path);
    if (o.format == FCT_FMT_AUTO) o.format = FCT_FMT_OFF;
    if (!strcmp(path, "-")) return fct_mesh_write_file(stdout, "<stdout>", m, &o);
    /* What would be refused is refused before anything is opened: a
     * multiply linked file is written in place, and an unknown format or a
     * missing mesh found after opening it had already emptied it. */
    if (!m) return fct_error_set(FCT_ERR_INVALID, "cannot write '%s': no mesh", path);
    if (o.format != FCT_FMT_OFF && o.format != FCT_FMT_PLY && o.format != FCT_FMT_OBJ &&
        o.format != FCT_FMT_STL)
        return fct_error_set(FCT_ERR_INVALID, "cannot write '%s': unknown format %d", path,
                             (int)o.format);
    if (stl_refused(m, o.format, path) || float_refused(m, o.format, o.binary, path))
        return FCT_ERR_INVALID;
    size_t cap = strlen(path) + PATH_MAX + 64;
    char *tmp = malloc(cap), *dest = malloc(cap), *buf = NULL;
    FILE *fp = NULL;
    int rc = tmp && dest ? open_target(path, tmp, dest, cap, &fp)
                         : fct_error_set(FCT_ERR_NOMEM, "cannot write '%s': out of memory", path);
    if (rc) goto done;
    static const size_t bufsize = 1 << 20;
    if ((buf = malloc(bufsize))) setvbuf(fp, buf, _IOFBF, bufsize);
    rc = write_stream(m, fp, path, &o, 1);
    if (fclose(fp) != 0 && !rc)
        rc = fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    if (tmp[0] && !rc && rename(tmp, dest) != 0)
        rc = fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    if (tmp[0] && rc) unlink(tmp);
done:
    free(buf);
    free(tmp);
    free(dest);
    return rc;
}
