/* PLY reader: ascii, binary_little_endian and binary_big_endian; any
 * property order and type (char/uchar/short/ushort/int/uint/float/double and
 * the int8/uint8/.../float64 names); the face list named vertex_indices or
 * vertex_index with any count and index type; per-face red/green/blue/alpha
 * as colours; every other element and property (lists included) skipped.
 * Text errors name the line, binary ones the byte offset. */
#include "io_ply.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

/* ---- values ------------------------------------------------------------------ */

static inline uint64_t load(const uint8_t *p, unsigned size, int be)
{
    uint64_t v;
    switch (size) {
    case 1: return *p;
    case 2: {
        uint16_t x;
        memcpy(&x, p, 2);
        if (be != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)) x = __builtin_bswap16(x);
        return x;
    }
    case 4: {
        uint32_t x;
        memcpy(&x, p, 4);
        if (be != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)) x = __builtin_bswap32(x);
        return x;
    }
    default:
        memcpy(&v, p, 8);
        if (be != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)) v = __builtin_bswap64(v);
        return v;
    }
}

static inline double as_double(uint64_t b, int t)
{
    switch (t) {
    case T_I8: return (int8_t)b;
    case T_U8: return (uint8_t)b;
    case T_I16: return (int16_t)b;
    case T_U16: return (uint16_t)b;
    case T_I32: return (int32_t)b;
    case T_U32: return (uint32_t)b;
    case T_F32: {
        uint32_t u = (uint32_t)b;
        float f;
        memcpy(&f, &u, 4);
        return f;
    }
    default: {
        double d;
        memcpy(&d, &b, 8);
        return d;
    }
    }
}

/* An integer-valued property (list count or index) as int64; returns 0 when
 * the value is not an integer in range. */
static inline int as_int(uint64_t b, int t, int64_t *out)
{
    switch (t) {
    case T_I8: *out = (int8_t)b; return 1;
    case T_U8: *out = (uint8_t)b; return 1;
    case T_I16: *out = (int16_t)b; return 1;
    case T_U16: *out = (uint16_t)b; return 1;
    case T_I32: *out = (int32_t)b; return 1;
    case T_U32: *out = (uint32_t)b; return 1;
    default: {
        double d = as_double(b, t);
        if (!(d >= -9e15 && d <= 9e15) || d != floor(d)) return 0;
        *out = (int64_t)d;
        return 1;
    }
    }
}

static uint8_t color_byte(double v, int t)
{
    double x = is_float_type(t) ? v * 255.0 : v;
    x = x < 0 ? 0 : x > 255 ? 255 : x;
    return (uint8_t)(x + 0.5);
}

/* ---- reading ------------------------------------------------------------------ */

typedef struct ply_reader {
    const ply_header *h;
    const char *data;
    size_t size;
    fcti_text t; /* ascii cursor */
    size_t off;  /* binary cursor */
    int be;
} ply_reader;

static int berr(const ply_reader *r, int st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int berr(const ply_reader *r, int st, const char *fmt, ...)
{
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (r->h->format == 0) return fct_error_set(st, "line %u: %s", r->t.line, msg);
    return fct_error_set(st, "offset %zu: %s", r->off, msg);
}

/* Read one value of type t (binary or ascii) into *bits, as raw bits for
 * binary and converted for ascii (ints as int64 bits, floats as double). */
static int read_value(ply_reader *r, int t, double *d, int64_t *i, int want_int, const char *what,
                      uint64_t item)
{
    if (r->h->format) {
        unsigned s = tsize[t];
        if (r->size - r->off < s)
            return berr(r, FCT_ERR_PARSE, "unexpected end of file in %s %llu", what,
                        (unsigned long long)item);
        uint64_t b = load((const uint8_t *)r->data + r->off, s, r->be);
        r->off += s;
        if (want_int) {
            if (!as_int(b, t, i))
                return berr(r, FCT_ERR_PARSE, "%s %llu: not an integer", what,
                            (unsigned long long)item);
        } else {
            *d = as_double(b, t);
        }
        return FCT_OK;
    }
    fcti_text *tx = &r->t;
    fcti_skip_space(tx, 0);
    if (tx->p >= tx->end)
        return berr(r, FCT_ERR_PARSE, "unexpected end of file in %s %llu", what,
                    (unsigned long long)item);
    const char *q;
    if (want_int || !is_float_type(t)) {
        int64_t v;
        q = fct_parse_i64(&v, tx->p, tx->end);
        if (q && fcti_is_sep(tx, q)) {
            if (want_int) *i = v;
            else *d = (double)v;
            tx->p = q;
            return FCT_OK;
        }
        if (want_int)
            return berr(r, FCT_ERR_PARSE, "%s %llu: expected an integer", what,
                        (unsigned long long)item);
    }
    q = fct_parse_double(d, tx->p, tx->end);
    if (!q || !fcti_is_sep(tx, q))
        return berr(r, FCT_ERR_PARSE, "%s %llu: expected a number", what, (unsigned long long)item);
    tx->p = q;
    return FCT_OK;
}

/* Skip an element we do not use. */
static int skip_element(ply_reader *r, const ply_elem *el)
{
    if (!el->np) return FCT_OK;
    if (r->h->format && el->fixed) {
        if (el->stride && el->count > (r->size - r->off) / el->stride)
            return berr(r, FCT_ERR_PARSE, "unexpected end of file in element '%s'", el->name);
        r->off += (size_t)el->count * el->stride;
        return FCT_OK;
    }
    for (uint64_t k = 0; k < el->count; k++)
        for (int j = 0; j < el->np; j++) {
            const ply_prop *pr = &el->props[j];
            double d;
            int64_t n = 1;
            int rc;
            if (pr->ctype) {
                if ((rc = read_value(r, pr->ctype, &d, &n, 1, el->name, k))) return rc;
                if (n < 0)
                    return berr(r, FCT_ERR_PARSE, "%s %llu: negative list length", el->name,
                                (unsigned long long)k);
                if (r->h->format) {
                    if ((uint64_t)n > (r->size - r->off) / tsize[pr->type])
                        return berr(r, FCT_ERR_PARSE, "unexpected end of file in %s %llu", el->name,
                                    (unsigned long long)k);
                    r->off += (size_t)n * tsize[pr->type];
                    continue;
                }
            }
            for (int64_t i = 0; i < n; i++) {
                int64_t iv;
                if ((rc = read_value(r, pr->type, &d, &iv, 0, el->name, k))) return rc;
            }
        }
    return FCT_OK;
}

static int read_vertices(ply_reader *r, const ply_elem *el, double *pos)
{
    int rc;
    if (r->h->format && el->fixed) {
        /* Fixed-size binary vertices: direct loads at known offsets. */
        size_t off[3] = {0, 0, 0}, o = 0;
        int ty[3] = {0, 0, 0};
        for (int j = 0; j < el->np; j++) {
            int role = el->props[j].role;
            if (role >= R_X && role <= R_Z) {
                off[role - R_X] = o;
                ty[role - R_X] = el->props[j].type;
            }
            o += tsize[el->props[j].type];
        }
        if (el->count > (r->size - r->off) / el->stride)
            return berr(r, FCT_ERR_PARSE, "unexpected end of file in the vertices (%llu declared)",
                        (unsigned long long)el->count);
        const uint8_t *b = (const uint8_t *)r->data + r->off;
        for (uint64_t v = 0; v < el->count; v++, b += el->stride) {
            double *p = pos + 3 * v;
            for (int k = 0; k < 3; k++) {
                p[k] = as_double(load(b + off[k], tsize[ty[k]], r->be), ty[k]);
                if (!fcti_coord_ok(p[k])) {
                    char why[128];
                    r->off = (size_t)((const char *)b + off[k] - r->data);
                    return berr(r, FCT_ERR_PARSE, "vertex %llu: %s", (unsigned long long)v,
                                fcti_coord_problem(why, sizeof why, p[k]));
                }
            }
            if ((v & 0xffff) == 0) fcti_io_progress((const char *)b);
        }
        r->off = (size_t)((const char *)b - r->data);
        return FCT_OK;
    }
    for (uint64_t v = 0; v < el->count; v++) {
        for (int j = 0; j < el->np; j++) {
            const ply_prop *pr = &el->props[j];
            double d = 0;
            int64_t n = 1;
            if (pr->ctype) {
                if ((rc = read_value(r, pr->ctype, &d, &n, 1, "vertex", v))) return rc;
                if (n < 0)
                    return berr(r, FCT_ERR_PARSE, "vertex %llu: negative list length",
                                (unsigned long long)v);
                if (r->h->format) {
                    if ((uint64_t)n > (r->size - r->off) / tsize[pr->type])
                        return berr(r, FCT_ERR_PARSE, "unexpected end of file in vertex %llu",
                                    (unsigned long long)v);
                    r->off += (size_t)n * tsize[pr->type];
                    continue;
                }
                for (int64_t i = 0; i < n; i++) {
                    int64_t iv;
                    if ((rc = read_value(r, pr->type, &d, &iv, 0, "vertex", v))) return rc;
                }
                continue;
            }
            int64_t iv;
            if ((rc = read_value(r, pr->type, &d, &iv, 0, "vertex", v))) return rc;
            if (pr->role >= R_X && pr->role <= R_Z) {
                if (!fcti_coord_ok(d)) {
                    char why[128];
                    return berr(r, FCT_ERR_PARSE, "vertex %llu: %s", (unsigned long long)v,
                                fcti_coord_problem(why, sizeof why, d));
                }
                pos[3 * v + (size_t)(pr->role - R_X)] = d;
            }
        }
        if ((v & 0xffff) == 0) fcti_io_progress(r->h->format ? r->data + r->off : r->t.p);
    }
    return FCT_OK;
}

/* Binary faces holding only the index list: the common layout, read in a
 * tight loop. */
static int read_faces_binary_fast(ply_reader *r, const ply_elem *el, fcti_faces *fb)
{
    const ply_prop *pr = &el->props[0];
    const uint8_t *b = (const uint8_t *)r->data + r->off, *e = (const uint8_t *)r->data + r->size;
    unsigned cs = tsize[pr->ctype], is = tsize[pr->type];
    int be = r->be, ct = pr->ctype, it = pr->type;
    for (uint64_t f = 0; f < el->count; f++) {
        int64_t n = 0, iv = 0;
        if ((size_t)(e - b) < cs) goto eof;
        as_int(load(b, cs, be), ct, &n);
        if (n <= 0) {
            r->off = (size_t)((const char *)b - r->data);
            return berr(r, FCT_ERR_PARSE, "face %llu: %s vertex list", (unsigned long long)f,
                        n ? "negative length of its" : "empty");
        }
        b += cs;
        if ((uint64_t)n > (size_t)(e - b) / is) goto eof;
        uint32_t *ix = fcti_faces_add_fast(fb, (uint32_t)n);
        if (!ix) return FCT_ERR_NOMEM;
        for (int64_t i = 0; i < n; i++, b += is) {
            as_int(load(b, is, be), it, &iv);
            if (iv < 0 || iv > UINT32_MAX - 1) {
                r->off = (size_t)((const char *)b - r->data);
                return berr(r, FCT_ERR_INVALID, "face %llu: vertex index %lld out of range",
                            (unsigned long long)f, (long long)iv);
            }
            ix[i] = (uint32_t)iv;
        }
        if ((f & 0xffff) == 0) fcti_io_progress((const char *)b);
        continue;
    eof:
        r->off = (size_t)((const char *)b - r->data);
        return berr(r, FCT_ERR_PARSE, "unexpected end of file in face %llu of %llu",
                    (unsigned long long)f, (unsigned long long)el->count);
    }
    r->off = (size_t)((const char *)b - r->data);
    return FCT_OK;
}

static int read_faces(ply_reader *r, const ply_elem *el, fcti_faces *fb)
{
    int rc, has_color = 0;
    if (r->h->format && el->np == 1 && el->props[0].role == R_IDX &&
        !is_float_type(el->props[0].type))
        return read_faces_binary_fast(r, el, fb);
    for (int j = 0; j < el->np; j++)
        if (el->props[j].role >= R_RED) has_color = 1;
    for (uint64_t f = 0; f < el->count; f++) {
        uint8_t rgba[4] = {180, 180, 180, 255};
        int got_idx = 0;
        for (int j = 0; j < el->np; j++) {
            const ply_prop *pr = &el->props[j];
            double d = 0;
            int64_t n = 1, iv;
            if (!pr->ctype) {
                if ((rc = read_value(r, pr->type, &d, &iv, 0, "face", f))) return rc;
                if (pr->role >= R_RED) rgba[pr->role - R_RED] = color_byte(d, pr->type);
                continue;
            }
            if ((rc = read_value(r, pr->ctype, &d, &n, 1, "face", f))) return rc;
            if (n < 0)
                return berr(r, FCT_ERR_PARSE, "face %llu: negative list length",
                            (unsigned long long)f);
            size_t left = r->h->format ? (r->size - r->off) / tsize[pr->type]
                                       : (size_t)(r->t.end - r->t.p) / 2 + 1;
            if ((uint64_t)n > left)
                return berr(r, FCT_ERR_PARSE, "unexpected end of file in face %llu (list of %lld)",
                            (unsigned long long)f, (long long)n);
            if (pr->role != R_IDX || got_idx) {
                if (r->h->format) {
                    r->off += (size_t)n * tsize[pr->type];
                    continue;
                }
                for (int64_t i = 0; i < n; i++)
                    if ((rc = read_value(r, pr->type, &d, &iv, 0, "face", f))) return rc;
                continue;
            }
            got_idx = 1;
            if (n == 0)
                return berr(r, FCT_ERR_PARSE, "face %llu: empty vertex list",
                            (unsigned long long)f);
            uint32_t *ix = fcti_faces_add_fast(fb, (uint32_t)n);
            if (!ix) return FCT_ERR_NOMEM;
            if (r->h->format && !is_float_type(pr->type)) {
                /* binary integer indices: the hot loop */
                unsigned s = tsize[pr->type];
                const uint8_t *b = (const uint8_t *)r->data + r->off;
                for (int64_t i = 0; i < n; i++, b += s) {
                    if (!as_int(load(b, s, r->be), pr->type, &iv) || iv < 0 ||
                        iv > UINT32_MAX - 1) {
                        r->off = (size_t)((const char *)b - r->data);
                        return berr(r, FCT_ERR_INVALID, "face %llu: vertex index %lld out of range",
                                    (unsigned long long)f, (long long)iv);
                    }
                    ix[i] = (uint32_t)iv;
                }
                r->off += (size_t)n * s;
                continue;
            }
            for (int64_t i = 0; i < n; i++) {
                if ((rc = read_value(r, pr->type, &d, &iv, 1, "face", f))) return rc;
                if (iv < 0 || iv > UINT32_MAX - 1)
                    return berr(r, FCT_ERR_INVALID, "face %llu: vertex index %lld out of range",
                                (unsigned long long)f, (long long)iv);
                ix[i] = (uint32_t)iv;
            }
        }
        if (!got_idx)
            return berr(r, FCT_ERR_PARSE, "face %llu: no vertex_indices list",
                        (unsigned long long)f);
        if (has_color && (rc = fcti_faces_color(fb, rgba))) return rc;
        if ((f & 0xffff) == 0) fcti_io_progress(r->h->format ? r->data + r->off : r->t.p);
    }
    return FCT_OK;
}

/* The header must describe a mesh: a vertex element with x, y and z, and a
 * face element (when there is one) with a vertex index list.  *iv and *ifc
 * receive the two elements (ifc -1 when none). */
static int find_elements(int *iv, int *ifc, const ply_header *h, uint32_t body_line)
{
    *iv = *ifc = -1;
    for (int i = 0; i < h->ne; i++) {
        if (*iv < 0 && !strcmp(h->el[i].name, "vertex")) *iv = i;
        if (*ifc < 0 && !strcmp(h->el[i].name, "face")) *ifc = i;
    }
    if (*iv < 0)
        return fcti_ply_herr(FCT_ERR_PARSE, body_line - 1, "no vertex element in the header");
    int have[3] = {0, 0, 0};
    for (int j = 0; j < h->el[*iv].np; j++) {
        int role = h->el[*iv].props[j].role;
        if (role >= R_X && role <= R_Z) have[role - R_X] = 1;
    }
    if (!have[0] || !have[1] || !have[2])
        return fcti_ply_herr(FCT_ERR_PARSE, body_line - 1, "vertex element lacks x, y or z");
    if (*ifc >= 0) {
        int idx = 0;
        for (int j = 0; j < h->el[*ifc].np; j++) idx |= h->el[*ifc].props[j].role == R_IDX;
        if (!idx)
            return fcti_ply_herr(FCT_ERR_PARSE, body_line - 1,
                                 "face element has no vertex_indices list");
    }
    return FCT_OK;
}

/* Refuse counts the file cannot hold before allocating: in binary every
 * item takes at least min_size bytes, in ascii at least 2 per value. */
static int check_counts(const ply_header *h, int iv, int ifc, size_t size, size_t body,
                        uint32_t body_line)
{
    size_t left = size - body;
    for (int i = 0; i < h->ne; i++) {
        const ply_elem *el = &h->el[i];
        uint64_t per = h->format ? el->min_size : 2 * (uint64_t)el->np;
        if (!el->np) continue;
        if (el->count > (left + 1) / (per ? per : 1) || (i == iv && el->count > UINT32_MAX - 1) ||
            (i == ifc && el->count > UINT32_MAX - 1)) {
            if (h->format)
                return fct_error_set(FCT_ERR_LIMIT,
                                     "offset %zu: element '%s' declares %llu items but only %zu "
                                     "bytes follow",
                                     body, el->name, (unsigned long long)el->count, left);
            return fcti_ply_herr(FCT_ERR_LIMIT, body_line - 1,
                                 "element '%s' declares %llu items but only %zu bytes follow",
                                 el->name, (unsigned long long)el->count, left);
        }
        left -= (size_t)(el->count * per) < left ? (size_t)(el->count * per) : left;
    }
    return FCT_OK;
}

int fcti_read_ply(fct_mesh **out, const char *data, size_t size)
{
    ply_header *h = malloc(sizeof *h);
    fct_mesh *m = NULL;
    fcti_faces fb;
    memset(&fb, 0, sizeof fb);
    int rc, iv, ifc;
    *out = NULL;
    if (!h) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    size_t body = 0;
    uint32_t body_line = 1;
    if ((rc = fcti_ply_header(h, data, size, &body, &body_line))) goto done;
    if ((rc = find_elements(&iv, &ifc, h, body_line))) goto done;
    if ((rc = check_counts(h, iv, ifc, size, body, body_line))) goto done;
    if ((rc = fcti_mesh_alloc(&m, (uint32_t)h->el[iv].count))) goto done;
    ply_reader r = {h, data, size, {0}, body, h->format == 2};
    fcti_text_init(&r.t, data, size);
    r.t.p = data + body;
    r.t.line = body_line;
    /* every index takes at least one byte: the hint never outgrows the file */
    if (ifc >= 0) {
        size_t nf = (size_t)h->el[ifc].count, ni = 3 * nf < size ? 3 * nf : size;
        if ((rc = fcti_faces_init(&fb, nf, ni))) goto done;
    }
    for (int i = 0; i < h->ne; i++) {
        if (i == iv) rc = read_vertices(&r, &h->el[i], m->positions);
        else if (i == ifc) rc = read_faces(&r, &h->el[i], &fb);
        else rc = skip_element(&r, &h->el[i]);
        if (rc) goto done;
    }
    rc = fcti_faces_finish(&fb, m);
done:
    free(h);
    fcti_faces_free(&fb);
    if (rc) {
        fct_mesh_free(m);
        return rc;
    }
    *out = m;
    return FCT_OK;
}
