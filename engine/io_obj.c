/* Wavefront OBJ reader: `v x y z [w | r g b]`, `f` with a, a/b, a//c, a/b/c
 * and negative (relative) indices, polygons of any size, a backslash at the
 * end of a line continues it; every other statement (vt, vn, g, o, s,
 * usemtl, l, ...) and '#' comments are ignored. */
#include "io_internal.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

/* Blanks within a statement, including "\\\n" continuations. */
static void skip_blank_cont(fcti_text *t)
{
    for (;;) {
        fcti_skip_blank(t);
        const char *p = t->p;
        if (p < t->end && *p == '\\') {
            const char *q = p + 1;
            while (q < t->end && *q == '\r') q++;
            if (q < t->end && *q == '\n') {
                t->p = q + 1;
                t->line++;
                continue;
            }
        }
        return;
    }
}

static int at_stmt_end(fcti_text *t)
{
    skip_blank_cont(t);
    return t->p >= t->end || *t->p == '\n' || *t->p == '#';
}

/* Skip the rest of a statement, honouring continuations. */
static void skip_stmt(fcti_text *t)
{
    const char *p = t->p, *e = t->end;
    for (;;) {
        const char *nl = memchr(p, '\n', (size_t)(e - p));
        if (!nl) {
            t->p = e;
            return;
        }
        t->line++;
        const char *q = nl;
        while (q > t->p && q[-1] == '\r') q--;
        if (q > t->p && q[-1] == '\\') {
            p = nl + 1;
            continue;
        }
        t->p = nl + 1;
        return;
    }
}

/* Estimate the vertex and face counts from three 64 kB windows (start,
 * middle, end; the whole file when small), so the arrays are sized once
 * without reading the file twice.  The arrays still grow if this is low. */
static void estimate_counts(const char *d, size_t size, size_t *nv, size_t *nf)
{
    const size_t win = 65536;
    size_t starts[3] = {0, size / 2, size > win ? size - win : 0};
    int nwin = size <= 3 * win ? 1 : 3;
    double sv = 0, sf = 0, sb = 0;
    for (int k = 0; k < nwin; k++) {
        const char *p = d + starts[k], *e = nwin == 1 ? d + size : p + win;
        if (k > 0) { /* start at a line */
            const char *nl = memchr(p, '\n', (size_t)(e - p));
            p = nl ? nl + 1 : e;
        }
        const char *p0 = p;
        while (p < e) {
            if (e - p > 1 && (p[1] == ' ' || p[1] == '\t')) {
                if (p[0] == 'v') sv++;
                else if (p[0] == 'f') sf++;
            }
            const char *nl = memchr(p, '\n', (size_t)(e - p));
            if (!nl) break;
            p = nl + 1;
        }
        sb += (double)(p - p0);
    }
    double scale = sb > 0 ? (double)size / sb : 0;
    double v = sv * scale * 1.05 + 16, f = sf * scale * 1.05 + 16;
    double vmax = (double)size / 8 + 16,
           fmax = (double)size / 6 + 16; /* "v 0 0 0\n", "f 1 2 3\n" */
    *nv = (size_t)(v < vmax ? v : vmax);
    *nf = (size_t)(f < fmax ? f : fmax);
}

/* The reader's one pass over the file.  It is long on purpose: it is the
 * hot loop of reading (every byte of the file goes through it), kept in one
 * body so the cursor and the face list stay in locals; what is off that
 * path (counts, continuations, statement skipping) is in the helpers
 * above. */
int fcti_read_obj(fct_mesh **out, const char *data, size_t size)
{
    fcti_text t;
    fct_mesh *m = NULL;
    fcti_faces fb;
    memset(&fb, 0, sizeof fb);
    double *pos = NULL;
    size_t nv = 0, cap_v = 0;
    uint32_t *fv = NULL;
    size_t cap_fv = 0;
    uint32_t bad_line = 0;
    uint64_t bad_idx = 0;
    int rc = FCT_OK;
    *out = NULL;
    fcti_text_init(&t, data, size);
    size_t est_f;
    estimate_counts(data, size, &cap_v, &est_f);
    pos = fct_malloc_array(cap_v, 3 * sizeof(double));
    if (!pos || (rc = fcti_faces_init(&fb, est_f, 0))) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    for (uint64_t nstmt = 0;; nstmt++) {
        fcti_skip_space(&t, '#');
        if (t.p >= t.end) break;
        if ((nstmt & 0xffff) == 0) fcti_io_progress(t.p);
        const char *p = t.p;
        if ((unsigned char)p[0] < 0x20 || p[0] == 0x7f) {
            rc = fcti_text_error(FCT_ERR_PARSE, &t, "binary data (byte 0x%02x) in a text file",
                                 (unsigned char)p[0]);
            goto done;
        }
        char c0 = p[0], c1 = p + 1 < t.end ? p[1] : '\n';
        int blank1 = c1 == ' ' || c1 == '\t';
        if (c0 == 'v' && blank1) {
            if (nv == cap_v) {
                size_t nc = cap_v + cap_v / 2 + 16;
                double *np =
                    nv >= UINT32_MAX - 1 ? NULL : fct_realloc_array(pos, nc, 3 * sizeof(double));
                if (!np) {
                    rc = nv >= UINT32_MAX - 1
                             ? fcti_text_error(FCT_ERR_LIMIT, &t, "more than 2^32 vertices")
                             : fct_error_set(FCT_ERR_NOMEM, "out of memory");
                    goto done;
                }
                pos = np;
                cap_v = nc;
            }
            t.p += 2;
            for (int k = 0; k < 3; k++) {
                skip_blank_cont(&t);
                double *d = pos + 3 * nv + k;
                const char *q = fct_parse_double(d, t.p, t.end);
                if (!q || !fcti_is_sep(&t, q)) {
                    rc = fcti_text_error(FCT_ERR_PARSE, &t, "expected 3 coordinates after 'v'");
                    goto done;
                }
                if (!fcti_coord_ok(*d)) {
                    char why[128];
                    rc = fcti_text_error(FCT_ERR_PARSE, &t, "%s",
                                         fcti_coord_problem(why, sizeof why, *d));
                    goto done;
                }
                t.p = q;
            }
            nv++;
            skip_stmt(&t); /* w or vertex colours */
            continue;
        }
        if (c0 == 'f' && (c1 == '\n' || c1 == '\r')) {
            rc = fcti_text_error(FCT_ERR_PARSE, &t, "'f' with no vertices");
            goto done;
        }
        if (c0 == 'f' && blank1) {
            t.p += 2;
            size_t n = 0;
            while (!at_stmt_end(&t)) {
                int64_t v;
                const char *tok = t.p, *q = fct_parse_i64(&v, t.p, t.end);
                /* The index as written: a 20-digit one saturates v. */
                int tok_len = q ? (int)(q - tok < 40 ? q - tok : 40) : 0;
                if (!q) {
                    rc = fcti_text_error(FCT_ERR_PARSE, &t, "expected a vertex index in 'f'");
                    goto done;
                }
                /* a/b, a//c, a/b/c: only a matters */
                while (q < t.end && (*q == '/' || (unsigned)(*q - '0') < 10 || *q == '-')) q++;
                if (!fcti_is_sep(&t, q)) {
                    rc = fcti_text_error(FCT_ERR_PARSE, &t, "bad vertex reference in 'f'");
                    goto done;
                }
                t.p = q;
                if (v == 0) {
                    rc = fcti_text_error(FCT_ERR_PARSE, &t,
                                         "vertex index 0 (OBJ indices start at 1)");
                    goto done;
                }
                int64_t idx = v < 0 ? (int64_t)nv + v : v - 1;
                if (idx < 0 || idx > (int64_t)UINT32_MAX - 1) {
                    rc = fcti_text_error(FCT_ERR_INVALID, &t,
                                         "vertex index %.*s%s out of range (%zu vertices so far)",
                                         tok_len, tok, q - tok > 40 ? "..." : "", nv);
                    goto done;
                }
                if ((uint64_t)idx >= nv && !bad_line) {
                    bad_line = t.line;
                    bad_idx = (uint64_t)idx;
                }
                if (n == cap_fv) {
                    size_t nc = cap_fv * 2 + 16;
                    uint32_t *nf = n > UINT32_MAX / 2 ? NULL : realloc(fv, nc * sizeof *fv);
                    if (!nf) {
                        rc = fct_error_set(FCT_ERR_NOMEM, "out of memory");
                        goto done;
                    }
                    fv = nf;
                    cap_fv = nc;
                }
                fv[n++] = (uint32_t)idx;
            }
            if (n == 0) {
                rc = fcti_text_error(FCT_ERR_PARSE, &t, "'f' with no vertices");
                goto done;
            }
            uint32_t *ix = fcti_faces_add_fast(&fb, (uint32_t)n);
            if (!ix) {
                rc = FCT_ERR_NOMEM;
                goto done;
            }
            if (n) memcpy(ix, fv, n * sizeof *fv);
            skip_stmt(&t);
            continue;
        }
        skip_stmt(&t);
    }
    if (bad_line && bad_idx >= nv) {
        fct_error_set(FCT_ERR_INVALID, "line %u: vertex index %llu out of range (%zu vertices)",
                      bad_line, (unsigned long long)bad_idx + 1, nv);
        rc = FCT_ERR_INVALID;
        goto done;
    }
    if ((rc = fcti_mesh_alloc(&m, 0))) goto done;
    free(m->positions);
    m->positions = nv < cap_v ? realloc(pos, (nv ? nv : 1) * 3 * sizeof(double)) : pos;
    if (!m->positions) m->positions = pos;
    pos = NULL;
    m->n_vertices = (uint32_t)nv;
    rc = fcti_faces_finish(&fb, m);
done:
    free(pos);
    free(fv);
    fcti_faces_free(&fb);
    if (rc) {
        fct_mesh_free(m);
        return rc;
    }
    *out = m;
    return FCT_OK;
}
