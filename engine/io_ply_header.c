/* PLY header: format, elements and their properties, the roles the reader
 * gives them (coordinates, face indices, colours) (io_ply.h). */
#include "io_ply.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int type_of(const char *s, size_t n)
{
    static const struct {
        const char *name;
        int t;
    } names[] = {{"char", T_I8},   {"int8", T_I8},     {"uchar", T_U8},   {"uint8", T_U8},
                 {"short", T_I16}, {"int16", T_I16},   {"ushort", T_U16}, {"uint16", T_U16},
                 {"int", T_I32},   {"int32", T_I32},   {"uint", T_U32},   {"uint32", T_U32},
                 {"float", T_F32}, {"float32", T_F32}, {"double", T_F64}, {"float64", T_F64}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strlen(names[i].name) == n && !memcmp(names[i].name, s, n)) return names[i].t;
    return T_NONE;
}

/* ---- header ---------------------------------------------------------------- */

/* Next whitespace-separated word on the current header line. */
static int word(const char **p, const char *e, const char **w, size_t *n)
{
    const char *q = *p;
    while (q < e && (*q == ' ' || *q == '\t' || *q == '\r')) q++;
    const char *s = q;
    while (q < e && *q != ' ' && *q != '\t' && *q != '\r' && *q != '\n') q++;
    *w = s;
    *n = (size_t)(q - s);
    *p = q;
    return q > s;
}

static int eq(const char *w, size_t n, const char *lit)
{
    return strlen(lit) == n && !memcmp(w, lit, n);
}

int fcti_ply_herr(int st, uint32_t line, const char *fmt, ...)
{
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return fct_error_set(st, "line %u: %s", line, msg);
}

/* "element NAME COUNT" (q after the keyword, nl the line's end). */
static int element_line(ply_header *h, const char *q, const char *nl, uint32_t line)
{
    const char *w;
    size_t n;
    if (h->ne == MAX_ELEMS)
        return fcti_ply_herr(FCT_ERR_LIMIT, line, "more than %d elements", MAX_ELEMS);
    ply_elem *el = &h->el[h->ne++];
    if (!word(&q, nl, &w, &n)) return fcti_ply_herr(FCT_ERR_PARSE, line, "element without a name");
    snprintf(el->name, sizeof el->name, "%.*s", (int)n, w);
    word(&q, nl, &w, &n);
    int64_t c;
    const char *r = fct_parse_i64(&c, w, w + n);
    if (!r || r != w + n)
        return fcti_ply_herr(FCT_ERR_PARSE, line, "element '%s': expected a count", el->name);
    if (c < 0)
        return fcti_ply_herr(FCT_ERR_PARSE, line, "element '%s': negative count %lld", el->name,
                             (long long)c);
    el->count = (uint64_t)c;
    el->fixed = 1;
    return FCT_OK;
}

/* "property TYPE NAME" or "property list CTYPE TYPE NAME", and the role
 * the reader gives it. */
static int property_line(ply_header *h, const char *q, const char *nl, uint32_t line)
{
    const char *w;
    size_t n;
    if (!h->ne) return fcti_ply_herr(FCT_ERR_PARSE, line, "property before any element");
    ply_elem *el = &h->el[h->ne - 1];
    if (el->np == MAX_PROPS)
        return fcti_ply_herr(FCT_ERR_LIMIT, line, "more than %d properties", MAX_PROPS);
    ply_prop *pr = &el->props[el->np++];
    word(&q, nl, &w, &n);
    if (eq(w, n, "list")) {
        word(&q, nl, &w, &n);
        pr->ctype = type_of(w, n);
        if (!pr->ctype || is_float_type(pr->ctype))
            return fcti_ply_herr(FCT_ERR_PARSE, line, "bad list count type '%.*s'", (int)n, w);
        word(&q, nl, &w, &n);
        el->fixed = 0;
    }
    pr->type = type_of(w, n);
    if (!pr->type)
        return fcti_ply_herr(FCT_ERR_PARSE, line, "unknown property type '%.*s'", (int)n, w);
    if (!word(&q, nl, &w, &n)) return fcti_ply_herr(FCT_ERR_PARSE, line, "property without a name");
    if (pr->ctype) {
        if (eq(w, n, "vertex_indices") || eq(w, n, "vertex_index")) pr->role = R_IDX;
    } else if (eq(w, n, "x")) pr->role = R_X;
    else if (eq(w, n, "y")) pr->role = R_Y;
    else if (eq(w, n, "z")) pr->role = R_Z;
    else if (eq(w, n, "red")) pr->role = R_RED;
    else if (eq(w, n, "green")) pr->role = R_GREEN;
    else if (eq(w, n, "blue")) pr->role = R_BLUE;
    else if (eq(w, n, "alpha")) pr->role = R_ALPHA;
    el->min_size += pr->ctype ? tsize[pr->ctype] : tsize[pr->type];
    if (!pr->ctype) el->stride += tsize[pr->type];
    return FCT_OK;
}

/* One header line after the magic one ([p, nl)): *end set at end_header. */
static int header_line(ply_header *h, int *have_format, int *end, const char *p, const char *nl,
                       uint32_t line)
{
    const char *q = p, *w;
    size_t n;
    if (!word(&q, nl, &w, &n)) return FCT_OK; /* blank header line: tolerated */
    if (eq(w, n, "end_header")) {
        *end = 1;
        return FCT_OK;
    }
    if (eq(w, n, "comment") || eq(w, n, "obj_info")) return FCT_OK;
    if (eq(w, n, "format")) {
        word(&q, nl, &w, &n);
        if (eq(w, n, "ascii")) h->format = 0;
        else if (eq(w, n, "binary_little_endian")) h->format = 1;
        else if (eq(w, n, "binary_big_endian")) h->format = 2;
        else
            return fcti_ply_herr(FCT_ERR_UNSUPPORTED, line, "unknown PLY format '%.*s'", (int)n, w);
        *have_format = 1;
        return FCT_OK;
    }
    if (eq(w, n, "element")) return element_line(h, q, nl, line);
    if (eq(w, n, "property")) return property_line(h, q, nl, line);
    return fcti_ply_herr(FCT_ERR_PARSE, line, "unknown header keyword '%.*s'", (int)n, w);
}

int fcti_ply_header(ply_header *h, const char *data, size_t size, size_t *body, uint32_t *body_line)
{
    const char *p = data, *e = data + size;
    uint32_t line = 1;
    int have_format = 0, end = 0, rc;
    memset(h, 0, sizeof *h);
    h->format = -1;
    if (size >= 3 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
        (unsigned char)p[2] == 0xBF)
        p += 3;
    if (e - p < 3 || memcmp(p, "ply", 3) || (e - p > 3 && p[3] != '\n' && p[3] != '\r'))
        return fcti_ply_herr(FCT_ERR_PARSE, 1, "not a PLY file (no 'ply' magic line)");
    while (!end) {
        const char *nl = memchr(p, '\n', (size_t)(e - p));
        if (!nl)
            return fcti_ply_herr(FCT_ERR_PARSE, line,
                                 "unexpected end of file in the header (no end_header)");
        if (line > 1 && (rc = header_line(h, &have_format, &end, p, nl, line))) return rc;
        p = nl + 1;
        line++;
    }
    if (!have_format) return fcti_ply_herr(FCT_ERR_PARSE, line - 1, "no format line in the header");
    *body = (size_t)(p - data);
    *body_line = line;
    return FCT_OK;
}
