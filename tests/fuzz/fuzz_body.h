/* fuzz_body.h - what every reader fuzz target (and the corpus regression
 * test) does with one input: read it; when it reads, check the mesh's
 * invariants, write it as binary PLY to memory, read that back and require
 * the same vertices (bit for bit) and faces. */
#ifndef FCT_FUZZ_BODY_H
#define FCT_FUZZ_BODY_H

#include "facet_engine.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Returns 0 when the input was handled consistently (read or refused),
 * 1 when an invariant broke or the round trip could not be made (no memory
 * stream: a check not made is not a check passed); the fuzzer then aborts. */
static int fct_fuzz_one(const uint8_t *data, size_t size, fct_format fmt)
{
    fct_mesh *m = NULL, *r = NULL;
    int bad = 0;
    int rc = fct_mesh_read_memory(&m, data, size, fmt, "fuzz");
    if (rc) {
        /* refused: a message naming the input, no mesh */
        return m != NULL || !strstr(fct_last_error(), "'fuzz'");
    }
    if (!m || m->n_faces == 0) return 1;
    for (size_t i = 0; i < 3 * (size_t)m->n_triangles; i++)
        if (m->triangles[i] >= m->n_vertices) return 1;
    for (uint32_t t = 0; t < m->n_triangles; t++)
        if (fct_mesh_tri_face(m, t) >= m->n_faces) return 1;
    for (uint32_t f = 0; f < m->n_faces; f++) {
        const uint32_t *v = fct_mesh_face_verts(m, f);
        for (uint32_t i = 0; i < fct_mesh_face_size(m, f); i++)
            if (v[i] >= m->n_vertices) return 1;
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp) {
        bad = 1;
        goto done;
    }
    fct_mesh_write_opts o = {FCT_FMT_PLY, 1, (int)(size & 1), 1};
    rc = fct_mesh_write_file(fp, "mem.ply", m, &o);
    fclose(fp);
    if (rc) {
        bad = 1;
        goto done;
    }
    if (fct_mesh_read_memory(&r, buf, len, FCT_FMT_PLY, "mem.ply")) {
        bad = 1;
        goto done;
    }
    if (r->n_vertices != m->n_vertices || r->n_faces != m->n_faces ||
        memcmp(r->positions, m->positions, 24 * (size_t)m->n_vertices))
        bad = 1;
    for (uint32_t f = 0; !bad && f < m->n_faces; f++) {
        uint32_t n = fct_mesh_face_size(m, f);
        if (n != fct_mesh_face_size(r, f) ||
            memcmp(fct_mesh_face_verts(m, f), fct_mesh_face_verts(r, f), 4 * (size_t)n))
            bad = 1;
    }
done:
    free(buf);
    fct_mesh_free(r);
    fct_mesh_free(m);
    return bad;
}

#endif
