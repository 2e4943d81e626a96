/* bench_db: query latency, open time, recall and memory of the shape
 * database at 1k, 10k and 100k stored descriptors (synthetic clustered
 * vectors inserted directly), with the query vector of a real 20k-face mesh
 * for the end-to-end number; optionally a parallel load test.
 *
 *   bench_db [--sizes 1000,10000,100000] [--dir /tmp] [--load SECONDS]
 *            [--threads 20] [--checks 32,64,128,256,512] [--seed-db DB]
 *
 * Without --seed-db the vectors are 50 cluster centres plus independent
 * uniform noise in every dimension: a worst case for any approximate index
 * (no low-dimensional structure).  With --seed-db (a database indexed from
 * real models, e.g. SHREC 2007) every vector lies between two real
 * descriptors of one class plus 1 % noise: descriptors as a large real
 * collection would give them.
 *
 * Index throughput on real models is measured with the facetdb command
 * itself (see docs/database.md). */
#include "facet_db.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

static void rm_db(const char *path)
{
    char buf[4400];
    unlink(path);
    snprintf(buf, sizeof buf, "%s-wal", path);
    unlink(buf);
    snprintf(buf, sizeof buf, "%s-shm", path);
    unlink(buf);
    fct_db_index_file(buf, sizeof buf, path, FCT_DESC_POLY);
    unlink(buf);
}

static const fct_db_vectors *seeds; /* real descriptors, or NULL */

static void make_vector(float *x, uint32_t dim, uint64_t i, uint64_t *s)
{
    if (!seeds) {
        /* 50 class centres, each vector a centre plus independent noise. */
        uint64_t cs = (i % 50) * 7919 + 1;
        for (uint32_t j = 0; j < dim; j++)
            x[j] = (float)(fct_rand_unit(&cs) + 0.2 * fct_rand_unit(s));
        return;
    }
    size_t a = (size_t)(fct_rand_next(s) % seeds->n), b = a;
    for (int tries = 0; tries < 64; tries++) {
        b = (size_t)(fct_rand_next(s) % seeds->n);
        if (seeds->labels[a] == seeds->labels[b]) break;
    }
    double t = fct_rand_unit(s);
    const float *va = seeds->data + a * dim, *vb = seeds->data + b * dim;
    for (uint32_t j = 0; j < dim; j++) {
        double v = va[j] + t * (vb[j] - va[j]);
        x[j] = (float)(v + 0.01 * (fabs(va[j]) + fabs(vb[j]) + 1e-3) * (fct_rand_unit(s) - 0.5));
    }
}

static int fill(const char *path, uint32_t n, const float *real, uint32_t dim)
{
    fct_db *db = NULL;
    fct_desc_params p;
    fct_desc_params_default(&p);
    rm_db(path);
    if (fct_db_open(&db, path, FCT_DB_CREATE) || fct_db_params_check_set(db, &p)) goto fail;
    float *x = malloc(dim * sizeof *x);
    uint64_t s = 42;
    char name[64];
    for (uint32_t i = 0; i < n; i++) {
        if (i % 5000 == 0 && (i ? fct_db_commit(db) : 0, fct_db_begin(db))) goto fail;
        if (i == 0 && real) memcpy(x, real, dim * sizeof *x);
        else make_vector(x, dim, i, &s);
        fct_db_vector v = {FCT_DESC_POLY, fct_desc_version(FCT_DESC_POLY), dim, x};
        fct_db_entry e;
        memset(&e, 0, sizeof e);
        snprintf(name, sizeof name, "/bench/%u.off", i);
        e.model.path = name;
        e.model.name = name + 7;
        e.model.hash = fct_rand_next(&s);
        e.n_vectors = 1;
        e.vectors = &v;
        if (fct_db_put(NULL, NULL, db, &e)) goto fail;
    }
    free(x);
    if (fct_db_commit(db)) goto fail;
    fct_db_free(db);
    return 0;
fail:
    fprintf(stderr, "bench_db: %s\n", fct_last_error());
    fct_db_free(db);
    return -1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct load_ctx {
    const fct_db_index *ix;
    double until;
    uint64_t seed;
    double *lat;
    size_t n, cap, mismatches;
} load_ctx;

static void *load_worker(void *arg)
{
    load_ctx *c = arg;
    const fct_db_vectors *v = fct_db_index_vectors(c->ix);
    float *q = malloc(v->dim * sizeof *q);
    fct_db_hit a[10], b[10];
    while (fct_time_now() < c->until && c->n < c->cap) {
        size_t r = (size_t)(fct_rand_next(&c->seed) % v->n);
        for (uint32_t j = 0; j < v->dim; j++)
            q[j] = v->data[r * v->dim + j] + (float)(0.02 * (fct_rand_unit(&c->seed) - 0.5));
        double t = fct_time_now();
        fct_db_index_search(a, NULL, c->ix, q, 10, 0);
        c->lat[c->n++] = fct_time_now() - t;
        fct_db_index_search(b, NULL, c->ix, q, 1, 1);
        if (a[0].id != b[0].id) c->mismatches++;
    }
    free(q);
    return NULL;
}

int main(int argc, char **argv)
{
    const char *dir = "/tmp", *sizes_s = "1000,10000,100000", *checks_s = "32,64,128,256,512";
    const char *seed_db = NULL;
    double load_s = 0;
    int threads = 20;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--sizes")) sizes_s = argv[i + 1];
        else if (!strcmp(argv[i], "--dir")) dir = argv[i + 1];
        else if (!strcmp(argv[i], "--load")) load_s = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--threads")) threads = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--checks")) checks_s = argv[i + 1];
        else if (!strcmp(argv[i], "--seed-db")) seed_db = argv[i + 1];
    }
    fct_db *sdb = NULL;
    fct_db_vectors *sv = NULL;
    if (seed_db) {
        if (fct_db_open(&sdb, seed_db, FCT_DB_READONLY) ||
            fct_db_vectors_new(&sv, sdb, FCT_DESC_POLY) || sv->n < 2)
            return fprintf(stderr, "bench_db: %s\n", fct_last_error()), 1;
        seeds = sv;
        printf("vectors derived from %zu real descriptors in %s\n", sv->n, seed_db);
    } else {
        printf("vectors: 50 clusters + independent uniform noise (worst case)\n");
    }
    fct_desc_params p;
    fct_desc_params_default(&p);
    uint32_t dim = fct_desc_dim(FCT_DESC_POLY, &p);

    /* A real 20k-face query: a UV sphere of 100 x 101 -> 20000 triangles. */
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    fct_polygonization *poly[FCT_DESC_MAX_EPS] = {0};
    float *real = malloc(dim * sizeof *real);
    double t0 = fct_time_now();
    if (fct_gen_sphere(&m, 1, 100, 101) || fct_halfedge_new(&he, m)) return 1;
    for (uint32_t l = 0; l < p.n_eps; l++) {
        fct_poly_opts o;
        fct_poly_opts_default(&o);
        o.eps = p.eps[l];
        if (fct_poly_new(&poly[l], m, he, &o)) return 1;
    }
    fct_desc_input in = {m, he, p.n_eps, (const fct_polygonization *const *)poly};
    if (fct_desc_compute(real, dim, FCT_DESC_POLY, &p, &in) < 0) return 1;
    printf("query mesh: %u triangles, analysis (half-edge, %u polygonizations, poly "
           "descriptor) %.1f ms\n",
           m->n_triangles, p.n_eps, (fct_time_now() - t0) * 1e3);

    char path[4200];
    snprintf(path, sizeof path, "%s/bench_db.%ld.db", dir, (long)getpid());
    printf("%8s  %9s  %9s  %9s  %9s  %10s  %10s  %8s\n", "vectors", "fill_s", "open1_ms",
           "open2_ms", "exact_ms", "kd_ms", "real_q_ms", "recall10");
    const char *sp = sizes_s;
    while (*sp) {
        uint32_t n = (uint32_t)strtoul(sp, (char **)&sp, 10);
        if (*sp == ',') sp++;
        double tf = fct_time_now();
        if (fill(path, n, real, dim)) return 1;
        tf = fct_time_now() - tf;
        fct_db *db = NULL;
        fct_db_index *ix = NULL;
        fct_db_index_opts o;
        fct_db_index_opts_default(&o);
        /* open 1: builds and saves the forest; open 2: loads the file. */
        double to1 = fct_time_now();
        if (fct_db_open(&db, path, FCT_DB_READONLY) ||
            fct_db_index_open(&ix, NULL, 0, db, FCT_DESC_POLY, &o))
            return fprintf(stderr, "bench_db: %s\n", fct_last_error()), 1;
        to1 = fct_time_now() - to1;
        fct_db_index_free(ix);
        fct_db_free(db);
        double to2 = fct_time_now();
        char notice[512];
        if (fct_db_open(&db, path, FCT_DB_READONLY) ||
            fct_db_index_open(&ix, notice, sizeof notice, db, FCT_DESC_POLY, &o))
            return 1;
        to2 = fct_time_now() - to2;
        if (notice[0]) printf("  notice: %s\n", notice);
        const fct_db_vectors *v = fct_db_index_vectors(ix);
        fct_db_hit a[10], b[10];
        uint64_t s = 9;
        float *q = malloc(dim * sizeof *q);
        int nq = 300, hits = 0;
        double te = 0, tk = 0;
        for (int t = 0; t < nq; t++) {
            size_t r = (size_t)(fct_rand_next(&s) % v->n);
            for (uint32_t j = 0; j < dim; j++)
                q[j] = v->data[r * dim + j] + (float)(0.02 * (fct_rand_unit(&s) - 0.5));
            double x = fct_time_now();
            fct_db_index_search(a, NULL, ix, q, 10, 1);
            te += fct_time_now() - x;
            x = fct_time_now();
            int nb = fct_db_index_search(b, NULL, ix, q, 10, 0);
            tk += fct_time_now() - x;
            for (int i = 0; i < 10; i++)
                for (int j = 0; j < nb; j++) hits += a[i].id == b[j].id;
        }
        double tr = fct_time_now();
        fct_db_index_search(b, NULL, ix, real, 10, 0);
        tr = fct_time_now() - tr;
        if (b[0].distance != 0) printf("  the real query's own vector was not found first\n");
        printf("%8u  %9.2f  %9.1f  %9.1f  %9.3f  %10.3f  %10.3f  %8.3f  (%s)\n", n, tf, to1 * 1e3,
               to2 * 1e3, te / nq * 1e3, tk / nq * 1e3, tr * 1e3, (double)hits / (10.0 * nq),
               fct_db_index_method(ix) == FCT_DB_METHOD_KDTREE ? "kd-forest" : "exact");
        fflush(stdout);

        /* At the largest size: recall and latency against `checks`. */
        if (!*sp && fct_db_index_method(ix) == FCT_DB_METHOD_KDTREE) {
            printf("  checks sweep at %u vectors (8 trees; rebuilt in memory, not saved):\n", n);
            const char *cp = checks_s;
            while (*cp) {
                int ch = (int)strtol(cp, (char **)&cp, 10);
                if (*cp == ',') cp++;
                fct_db_index_opts oc = o;
                oc.checks = ch;
                oc.save = 0;
                fct_db_index *ic = NULL;
                if (fct_db_index_open(&ic, NULL, 0, db, FCT_DESC_POLY, &oc)) return 1;
                hits = 0;
                tk = 0;
                s = 9;
                for (int t = 0; t < nq; t++) {
                    size_t r = (size_t)(fct_rand_next(&s) % v->n);
                    for (uint32_t j = 0; j < dim; j++)
                        q[j] = v->data[r * dim + j] + (float)(0.02 * (fct_rand_unit(&s) - 0.5));
                    fct_db_index_search(a, NULL, ix, q, 10, 1);
                    double x = fct_time_now();
                    int nb = fct_db_index_search(b, NULL, ic, q, 10, 0);
                    tk += fct_time_now() - x;
                    for (int i = 0; i < 10; i++)
                        for (int j = 0; j < nb; j++) hits += a[i].id == b[j].id;
                }
                printf("    checks %4d: recall@10 %.3f, %.3f ms/query\n", ch,
                       (double)hits / (10.0 * nq), tk / nq * 1e3);
                fct_db_index_free(ic);
            }
        }
        if (load_s > 0 && n == 10000) {
            pthread_t *th = calloc((size_t)threads, sizeof *th);
            load_ctx *c = calloc((size_t)threads, sizeof *c);
            double until = fct_time_now() + load_s;
            for (int i = 0; i < threads; i++) {
                c[i] = (load_ctx){ix, until, 1000u + (uint64_t)i, NULL, 0, 20000000, 0};
                c[i].lat = malloc(c[i].cap * sizeof(double));
                pthread_create(&th[i], NULL, load_worker, &c[i]);
            }
            size_t total = 0, mism = 0;
            for (int i = 0; i < threads; i++) {
                pthread_join(th[i], NULL);
                total += c[i].n;
                mism += c[i].mismatches;
            }
            double *all = malloc((total ? total : 1) * sizeof *all);
            size_t k = 0;
            for (int i = 0; i < threads; i++) {
                memcpy(all + k, c[i].lat, c[i].n * sizeof *all);
                k += c[i].n;
                free(c[i].lat);
            }
            qsort(all, total, sizeof *all, cmp_double);
            printf("  load: %d threads x %.0f s on %u vectors: %zu queries, p50 %.3f ms, p99 %.3f "
                   "ms, top-1 differs from exact in %zu\n",
                   threads, load_s, n, total, total ? all[total / 2] * 1e3 : 0,
                   total ? all[(size_t)(total * 0.99)] * 1e3 : 0, mism);
            free(all);
            free(th);
            free(c);
        }
        free(q);
        fct_db_index_free(ix);
        fct_db_free(db);
        rm_db(path);
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("peak memory: %.1f MB\n", ru.ru_maxrss / 1024.0);
    for (uint32_t l = 0; l < p.n_eps; l++) fct_poly_free(poly[l]);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    free(real);
    fct_db_vectors_free(sv);
    fct_db_free(sdb);
    return 0;
}
