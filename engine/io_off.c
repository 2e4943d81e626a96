/* OFF reader (Geomview): [ST][C][N]OFF headers, '#' comments, blank lines,
 * counts on the header line or the next, one vertex per line (extra values
 * such as normals, colours and texture coordinates are skipped), polygon
 * faces with optional per-face colours (3 or 4 values, integers 0-255 or
 * floats 0-1; a single colour-map index is ignored). */
#include "io_internal.h"

#include <math.h>
#include <string.h>

#define ERR(st, t, ...) fcti_text_error((st), (t), __VA_ARGS__)

/* Parse a count token: a non-negative integer below 2^32. */
static int read_count(fcti_text *t, uint64_t *out, const char *what)
{
    fcti_skip_space(t, '#');
    if (t->p >= t->end) return ERR(FCT_ERR_PARSE, t, "unexpected end of file: expected %s", what);
    int64_t v;
    const char *q = fct_parse_i64(&v, t->p, t->end);
    if (!q || !fcti_is_sep(t, q)) return ERR(FCT_ERR_PARSE, t, "expected %s", what);
    if (v < 0) return ERR(FCT_ERR_PARSE, t, "negative %s (%lld)", what, (long long)v);
    if (v > (int64_t)UINT32_MAX - 1)
        return ERR(FCT_ERR_LIMIT, t, "%s too large (%lld)", what, (long long)v);
    t->p = q;
    *out = (uint64_t)v;
    return FCT_OK;
}

/* Optional per-face colour: the values left on the face's line. */
static int read_face_color(fcti_text *t, fcti_faces *fb)
{
    double v[4];
    int n = 0, is_float = 0;
    while (!fcti_at_eol(t, '#')) {
        const char *s = t->p;
        double d;
        const char *q = fct_parse_double(&d, s, t->end);
        if (!q || !fcti_is_sep(t, q))
            return ERR(FCT_ERR_PARSE, t, "expected a colour value after the face's vertices");
        for (const char *c = s; c < q; c++)
            if (*c == '.' || *c == 'e' || *c == 'E') is_float = 1;
        if (!isfinite(d)) return ERR(FCT_ERR_PARSE, t, "colour value is not finite");
        if (n < 4) v[n] = d;
        n++;
        t->p = q;
    }
    if (n != 3 && n != 4) return FCT_OK; /* none, a colour-map index, or unknown: no colour */
    uint8_t rgba[4] = {0, 0, 0, 255};
    for (int k = 0; k < n; k++) {
        double x = is_float ? v[k] * 255.0 : v[k];
        x = x < 0 ? 0 : x > 255 ? 255 : x;
        rgba[k] = (uint8_t)(x + 0.5);
    }
    return fcti_faces_color(fb, rgba);
}

/* The reader's one pass over the file.  It is long on purpose: it is the
 * hot loop of reading (every byte of the file goes through it), kept in one
 * body so the cursor and the face list stay in locals; counts and colours
 * are in the helpers above. */
int fcti_read_off(fct_mesh **out, const char *data, size_t size)
{
    fcti_text t;
    fct_mesh *m = NULL;
    fcti_faces fb;
    memset(&fb, 0, sizeof fb);
    int rc = FCT_OK;
    *out = NULL;
    fcti_text_init(&t, data, size);
    if (size >= 3 && (unsigned char)data[0] == 0xEF && (unsigned char)data[1] == 0xBB &&
        (unsigned char)data[2] == 0xBF)
        t.p += 3;
    fcti_skip_space(&t, '#');
    /* Header keyword: [ST][C][N][4][n]OFF; absent in some files. */
    const char *h = t.p;
    while (h < t.end && h - t.p < 8 && *h != 'O' && !fcti_is_sep(&t, h)) h++;
    if (t.end - h >= 3 && !memcmp(h, "OFF", 3) && fcti_is_sep(&t, h + 3)) {
        for (const char *c = t.p; c < h; c++)
            if (*c == '4' || *c == 'n') {
                rc = ERR(FCT_ERR_UNSUPPORTED, &t, "%.*s files (not 3D) are not supported",
                         (int)(h + 3 - t.p), t.p);
                goto done;
            }
        t.p = h + 3;
    } else if (t.p < t.end && !((unsigned)(*t.p - '0') < 10)) {
        rc = ERR(FCT_ERR_PARSE, &t, "expected the OFF header or the vertex count");
        goto done;
    }
    uint64_t nv, nf;
    if ((rc = read_count(&t, &nv, "vertex count")) || (rc = read_count(&t, &nf, "face count")))
        goto done;
    uint32_t count_line = t.line;
    fcti_skip_line(&t); /* edge count (ignored) and the rest of the line */
    /* Each vertex takes at least 6 bytes ("0 0 0\n"), each face 2 ("0\n"):
     * refuse what cannot fit before allocating anything. */
    size_t left = (size_t)(t.end - t.p);
    if (nv > (left + 1) / 6 || nf > (left + 1 - 6 * nv) / 2) {
        t.line = count_line;
        rc = ERR(FCT_ERR_LIMIT, &t,
                 "header declares %llu vertices and %llu faces but only %zu bytes follow",
                 (unsigned long long)nv, (unsigned long long)nf, left);
        goto done;
    }
    if ((rc = fcti_mesh_alloc(&m, (uint32_t)nv))) goto done;
    double *pos = m->positions;
    for (uint32_t v = 0; v < nv; v++) {
        for (int k = 0; k < 3; k++) {
            if (k == 0) fcti_skip_space(&t, '#');
            else fcti_skip_blank(&t); /* a vertex is one line */
            const char *q = fct_parse_double(pos + 3 * (size_t)v + k, t.p, t.end);
            if (!q || !fcti_is_sep(&t, q)) {
                rc = ERR(FCT_ERR_PARSE, &t,
                         t.p >= t.end ? "unexpected end of file in vertex %u of %llu"
                                      : "vertex %u of %llu: expected 3 coordinates",
                         v, (unsigned long long)nv);
                goto done;
            }
            if (!fcti_coord_ok(pos[3 * (size_t)v + k])) {
                char why[128];
                rc = ERR(FCT_ERR_PARSE, &t, "vertex %u: %s", v,
                         fcti_coord_problem(why, sizeof why, pos[3 * (size_t)v + k]));
                goto done;
            }
            t.p = q;
        }
        fcti_skip_line(&t); /* normals, colours, texture coordinates */
        if ((v & 0xffff) == 0) fcti_io_progress(t.p);
    }
    if ((rc = fcti_faces_init(&fb, nf, 3 * nf))) goto done;
    for (uint32_t f = 0; f < nf; f++) {
        fcti_skip_space(&t, '#');
        uint64_t n;
        const char *q = fct_parse_u64(&n, t.p, t.end);
        if (!q || !fcti_is_sep(&t, q)) {
            rc = ERR(FCT_ERR_PARSE, &t,
                     t.p >= t.end ? "unexpected end of file in face %u of %llu"
                                  : "face %u: expected its vertex count",
                     f, (unsigned long long)nf);
            goto done;
        }
        t.p = q;
        if (n == 0) {
            rc = ERR(FCT_ERR_PARSE, &t, "face %u has no vertices", f);
            goto done;
        }
        if (n > (size_t)(t.end - t.p) / 2 + 1) {
            rc = ERR(FCT_ERR_LIMIT, &t, "face %u declares %llu vertices, more than the file holds",
                     f, (unsigned long long)n);
            goto done;
        }
        uint32_t *ix = fcti_faces_add_fast(&fb, (uint32_t)n);
        if (!ix) {
            rc = FCT_ERR_NOMEM;
            goto done;
        }
        for (uint32_t i = 0; i < n; i++) {
            fcti_skip_blank(&t);
            const char *s = t.p, *e = t.end;
            uint64_t x = 0;
            const char *c = s;
            /* integers by hand: this loop is the hot path of big files */
            while (c < e && (unsigned)(*c - '0') < 10 && c - s < 12)
                x = x * 10 + (uint64_t)(*c++ - '0');
            if (c == s || !fcti_is_sep(&t, c) || x >= nv) {
                if (c > s && fcti_is_sep(&t, c))
                    rc = ERR(FCT_ERR_INVALID, &t,
                             "face %u: vertex index %llu out of range (%llu vertices)", f,
                             (unsigned long long)x, (unsigned long long)nv);
                else if (s >= e)
                    rc = ERR(FCT_ERR_PARSE, &t, "unexpected end of file in face %u of %llu", f,
                             (unsigned long long)nf);
                else
                    rc = ERR(FCT_ERR_PARSE, &t, "face %u: expected %llu vertex indices", f,
                             (unsigned long long)n);
                goto done;
            }
            ix[i] = (uint32_t)x;
            t.p = c;
        }
        if ((rc = read_face_color(&t, &fb))) goto done;
        if ((f & 0xffff) == 0) fcti_io_progress(t.p);
    }
    rc = fcti_faces_finish(&fb, m);
done:
    fcti_faces_free(&fb);
    if (rc) {
        fct_mesh_free(m);
        return rc;
    }
    *out = m;
    return FCT_OK;
}
