/* What every reader builds with: growing face lists that stay a plain
 * triangle array while every face is a triangle (fcti_faces), and the
 * "line N: ..." message of the text readers (io_internal.h). */
#include "io_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fcti_faces_init(fcti_faces *b, size_t faces, size_t indices)
{
    memset(b, 0, sizeof *b);
    if (faces > UINT32_MAX) faces = UINT32_MAX;
    if (faces < 16) faces = 16;
    if (indices < 3 * faces) indices = 3 * faces;
    b->idx = fct_malloc_array(indices, sizeof(uint32_t));
    if (!b->idx) return FCT_ERR_NOMEM;
    b->cap = (uint32_t)faces;
    b->cap_idx = indices;
    return FCT_OK;
}

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    size_t c = *cap ? *cap : 16;
    while (c < need) c = c > SIZE_MAX / 4 ? need : c + c / 2 + 16;
    if (c > SIZE_MAX / elem) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    void *np = fct_realloc_array(*p, c, elem);
    if (!np) return FCT_ERR_NOMEM;
    *p = np;
    *cap = c;
    return FCT_OK;
}

static int faces_grow(fcti_faces *b)
{
    size_t cap = b->cap;
    if (cap >= UINT32_MAX) return fct_error_set(FCT_ERR_LIMIT, "more than 2^32 faces");
    size_t nc = cap + cap / 2 + 16;
    if (nc > UINT32_MAX) nc = UINT32_MAX;
    if (b->sizes) {
        uint32_t *s = fct_realloc_array(b->sizes, nc, sizeof *s);
        if (!s) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
        b->sizes = s;
    }
    if (b->colors) {
        uint8_t *c = realloc(b->colors, nc * 4);
        if (!c) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
        b->colors = c;
    }
    b->cap = (uint32_t)nc;
    return FCT_OK;
}

uint32_t *fcti_faces_add(fcti_faces *b, uint32_t size)
{
    if (b->n == b->cap && faces_grow(b)) return NULL;
    if (size != 3 && !b->sizes) {
        b->sizes = fct_malloc_array(b->cap, sizeof(uint32_t));
        if (!b->sizes) return NULL;
        for (uint32_t i = 0; i < b->n; i++) b->sizes[i] = 3;
    }
    if (b->n_idx + size > UINT32_MAX) {
        fct_error_set(FCT_ERR_LIMIT, "more than 2^32 face indices");
        return NULL;
    }
    if (b->n_idx + size > b->cap_idx &&
        grow((void **)&b->idx, &b->cap_idx, b->n_idx + size, sizeof(uint32_t)))
        return NULL;
    if (b->sizes) b->sizes[b->n] = size;
    if (b->colors) memcpy(b->colors + 4 * (size_t)b->n, "\xb4\xb4\xb4\xff", 4);
    uint32_t *r = b->idx + b->n_idx;
    b->n_idx += size;
    b->n++;
    return r;
}

int fcti_faces_color(fcti_faces *b, const uint8_t rgba[4])
{
    if (!b->n) return FCT_OK;
    if (!b->colors) {
        b->colors = fct_malloc_array(b->cap, 4);
        if (!b->colors) return FCT_ERR_NOMEM;
        for (uint32_t i = 0; i < b->n; i++)
            memcpy(b->colors + 4 * (size_t)i, "\xb4\xb4\xb4\xff", 4);
    }
    memcpy(b->colors + 4 * (size_t)(b->n - 1), rgba, 4);
    return FCT_OK;
}

int fcti_faces_finish(fcti_faces *b, fct_mesh *m)
{
    /* Trim over-allocation so the mesh holds no slack. */
    if (b->cap_idx > b->n_idx + b->n_idx / 16 + 64) {
        uint32_t *s = realloc(b->idx, (b->n_idx ? b->n_idx : 1) * sizeof(uint32_t));
        if (s) b->idx = s;
    }
    int rc = fcti_mesh_take_faces(m, b->n, b->sizes, b->idx, b->colors, NULL);
    memset(b, 0, sizeof *b);
    return rc;
}

void fcti_faces_free(fcti_faces *b)
{
    free(b->sizes);
    free(b->idx);
    free(b->colors);
    memset(b, 0, sizeof *b);
}

int fcti_text_error(int st, const fcti_text *t, const char *fmt, ...)
{
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return fct_error_set(st, "line %u: %s", t->line, msg);
}
