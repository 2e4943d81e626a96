/* bench_render: time an 800x600 picture of a ~100k-face model (target
 * <= 100 ms), the input in grey and its polygonization in colour, with and
 * without supersampling, and the PNG encoding.
 *
 *   bench_render [FACES] [REPEATS] [MESH]
 *
 * FACES (default 100000) sizes a generated UV sphere; MESH, when given,
 * is read instead.  Reports the best and the median of REPEATS (default 7)
 * runs in milliseconds, wall clock and process CPU time. */
#include "facet_engine.h"
#include "facet_render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* CPU seconds of this process: on a shared, loaded machine the wall clock
 * says more about the neighbours than about the renderer. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct job {
    fct_image *img;
    const fct_mesh *m;
    const fct_poly_view *v; /* NULL: the mesh in grey */
    fct_render_opts o;
    int png; /* also encode */
} job;

static int run(const job *j)
{
    int rc =
        j->v ? fct_render_poly(j->img, j->m, j->v, &j->o) : fct_render_mesh(j->img, j->m, &j->o);
    if (!rc && j->png) {
        uint8_t *buf = NULL;
        size_t len = 0;
        rc = fct_image_png_memory(&buf, &len, j->img);
        free(buf);
    }
    return rc;
}

static void time_job(const char *name, const job *j, int repeats)
{
    double *t = malloc(sizeof(double) * (size_t)repeats);
    double *c = malloc(sizeof(double) * (size_t)repeats);
    if (!t || !c) {
        free(t);
        free(c);
        return;
    }
    for (int r = 0; r < repeats; r++) {
        double t0 = fct_time_now(), c0 = cpu_now();
        if (run(j) != 0) {
            fprintf(stderr, "bench_render: %s\n", fct_last_error());
            free(t);
            free(c);
            return;
        }
        t[r] = 1e3 * (fct_time_now() - t0);
        c[r] = 1e3 * (cpu_now() - c0);
    }
    qsort(t, (size_t)repeats, sizeof *t, cmp_double);
    qsort(c, (size_t)repeats, sizeof *c, cmp_double);
    printf("%-38s wall best %6.1f median %6.1f ms   cpu best %6.1f median %6.1f ms\n", name, t[0],
           t[repeats / 2], c[0], c[repeats / 2]);
    free(t);
    free(c);
}

int main(int argc, char **argv)
{
    long faces = argc > 1 ? strtol(argv[1], NULL, 10) : 100000;
    int repeats = argc > 2 ? atoi(argv[2]) : 7;
    if (faces < 100) faces = 100;
    if (repeats < 1) repeats = 1;
    fct_mesh *m = NULL;
    int rc;
    if (argc > 3) {
        rc = fct_mesh_read(&m, argv[3], FCT_FMT_AUTO);
    } else {
        /* A UV sphere has 2 slices (stacks - 1) triangles: pick stacks = slices. */
        uint32_t k = (uint32_t)ceil(sqrt((double)faces / 2.0)) + 1;
        rc = fct_gen_sphere(&m, 1.0, k, k);
    }
    if (rc) {
        fprintf(stderr, "bench_render: %s\n", fct_last_error());
        return 1;
    }
    fct_halfedge *he = NULL;
    fct_polygonization *p = NULL;
    fct_poly_view v;
    if (fct_halfedge_new(&he, m) || fct_poly_new(&p, m, he, NULL)) {
        fprintf(stderr, "bench_render: %s\n", fct_last_error());
        return 1;
    }
    fct_poly_view_get(&v, p);
    printf("model: %u vertices, %u triangles, %u polygons at eps 0.985; 800x600\n", m->n_vertices,
           m->n_triangles, v.n_regions);
    fct_image *img = NULL;
    if (fct_image_new(&img, 800, 600, NULL)) return 1;
    job j = {img, m, NULL, {0}, 0};
    fct_render_opts_default(&j.o);
    j.o.supersample = 1;
    time_job("mesh, no supersampling", &j, repeats);
    j.o.supersample = 2;
    time_job("mesh, 2x2 supersampling (default)", &j, repeats);
    j.v = &v;
    j.o.supersample = 1;
    time_job("polygonization, no supersampling", &j, repeats);
    j.o.supersample = 2;
    time_job("polygonization, 2x2 (default)", &j, repeats);
    j.png = 1;
    time_job("polygonization, 2x2, + PNG encoding", &j, repeats);
    fct_image_free(img);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return 0;
}
