/* bench_descriptor: the descriptor's iteration loop, no database needed.
 *
 *   bench_descriptor FOLDER LABELS.csv [--kinds poly,d2,combo]
 *                    [--perturb all|none|rot|remesh|decimate|noise] [--jobs 2]
 *                    [--params TEXT] [--limit N]
 *
 * Reads every model named in LABELS.csv ("file,class") from FOLDER,
 * polygonizes it at the parameters' eps (paper options), computes each kind,
 * and prints the leave-one-out table (psbTable measures, fct_eval_new) per
 * kind; then builds perturbed copies of every model and prints, per kind and
 * perturbation, how often the copy's nearest original is of its class (and
 * is its source).  Also times the descriptor computation beyond the
 * polygonization.
 */
#include "desc_internal.h" /* block layout, for --tune */
#include "facet_descriptor.h"

#include "perturb.h"

#include <getopt.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_KINDS FCT_DESC_N_KINDS
#define MAX_CLASSES 256

typedef struct bench {
    const char *folder;
    uint32_t n;
    char **files;
    uint32_t *label;
    char *class_name[MAX_CLASSES];
    uint32_t n_classes;
    fct_desc_params params;
    uint32_t n_kinds;
    fct_desc_kind kinds[MAX_KINDS];
    uint32_t dim[MAX_KINDS];
    uint32_t off[MAX_KINDS], stride; /* vector of kind k at off[k] in a model's row */
    int variant;                     /* -1 originals, else a perturb_kind */
    float *vec;                      /* n * stride, current variant */
    double *t_poly, *t_desc;         /* per model seconds: polygonize; descriptor per kind */
    uint32_t *faces;
    int failed;
    pthread_mutex_t lock;
    uint32_t next;
} bench;

static int read_labels(bench *b, const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        fprintf(stderr, "bench: cannot read '%s'\n", path);
        return -1;
    }
    char line[1024];
    uint32_t cap = 0;
    while (fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\r\n")] = '\0';
        char *comma = strchr(line, ',');
        if (!comma || !strcmp(line, "file,class")) continue;
        *comma = '\0';
        const char *cls = comma + 1;
        uint32_t c = 0;
        while (c < b->n_classes && strcmp(b->class_name[c], cls)) c++;
        if (c == b->n_classes) {
            if (c == MAX_CLASSES) break;
            b->class_name[b->n_classes++] = strdup(cls);
        }
        if (b->n == cap) {
            cap = cap ? 2 * cap : 512;
            b->files = realloc(b->files, sizeof(char *) * cap);
            b->label = realloc(b->label, sizeof(uint32_t) * cap);
        }
        b->files[b->n] = strdup(line);
        b->label[b->n++] = c;
    }
    fclose(fp);
    return b->n ? 0 : -1;
}

/* Polygonize m at the params' eps and compute every kind into row. */
static int describe(bench *b, const fct_mesh *m, float *row, double *t_poly, double *t_desc)
{
    fct_halfedge *he = NULL;
    fct_polygonization *poly[FCT_DESC_MAX_EPS] = {0};
    int rc = fct_halfedge_new(&he, m);
    double t0 = fct_time_now();
    /* the paper-mode polygonizations only feed poly without smooth/rule */
    int need_poly = b->params.smooth == 0 && b->params.rule == 0 && b->params.taubin == 0;
    for (uint32_t e = 0; rc == 0 && need_poly && e < b->params.n_eps; e++) {
        fct_poly_opts o;
        fct_poly_opts_default(&o);
        o.eps = b->params.eps[e];
        rc = fct_poly_new(&poly[e], m, he, &o);
    }
    *t_poly = fct_time_now() - t0;
    fct_desc_input in = {m, he, b->params.n_eps, (const fct_polygonization *const *)poly};
    int kp = -1, kd = -1;
    for (uint32_t k = 0; k < b->n_kinds; k++) {
        if (b->kinds[k] == FCT_DESC_POLY) kp = (int)k;
        if (b->kinds[k] == FCT_DESC_D2) kd = (int)k;
    }
    for (uint32_t k = 0; rc == 0 && k < b->n_kinds; k++) {
        t0 = fct_time_now();
        if (b->kinds[k] == FCT_DESC_COMBO && kp >= 0 && kd >= 0 && kp < (int)k && kd < (int)k) {
            /* combo is poly followed by d2 * d2_weight (as fct_desc_compute
             * builds it): assemble it instead of computing both again */
            float *o = row + b->off[k];
            memcpy(o, row + b->off[kp], sizeof(float) * b->dim[kp]);
            for (uint32_t i = 0; i < b->dim[kd]; i++)
                o[b->dim[kp] + i] = (float)(row[b->off[kd] + i] * b->params.d2_weight);
            t_desc[k] = t_desc[kp] + t_desc[kd];
            continue;
        }
        int d = fct_desc_compute(row + b->off[k], b->dim[k], b->kinds[k], &b->params, &in);
        t_desc[k] = fct_time_now() - t0;
        if (d < 0) rc = d;
    }
    for (uint32_t e = 0; e < b->params.n_eps; e++) fct_poly_free(poly[e]);
    fct_halfedge_free(he);
    return rc;
}

static void *worker(void *arg)
{
    bench *b = arg;
    for (;;) {
        pthread_mutex_lock(&b->lock);
        uint32_t i = b->next++;
        pthread_mutex_unlock(&b->lock);
        if (i >= b->n) break;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", b->folder, b->files[i]);
        fct_mesh *m = NULL, *pm = NULL;
        int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
        if (rc == 0 && b->variant >= 0) {
            rc = perturb_mesh(&pm, m, (perturb_kind)b->variant, i + 1);
            fct_mesh_free(m);
            m = pm;
        }
        if (rc == 0) {
            b->faces[i] = m->n_triangles;
            rc = describe(b, m, b->vec + (size_t)i * b->stride, &b->t_poly[i],
                          &b->t_desc[(size_t)i * MAX_KINDS]);
        }
        if (rc) {
            fprintf(stderr, "bench: %s: %s\n", path, fct_last_error());
            pthread_mutex_lock(&b->lock);
            b->failed++;
            pthread_mutex_unlock(&b->lock);
        }
        fct_mesh_free(m);
    }
    return NULL;
}

static int run_variant(bench *b, int variant, int jobs)
{
    b->variant = variant;
    b->next = 0;
    b->failed = 0;
    pthread_t th[16];
    for (int j = 0; j < jobs; j++) pthread_create(&th[j], NULL, worker, b);
    for (int j = 0; j < jobs; j++) pthread_join(th[j], NULL);
    return b->failed ? -1 : 0;
}

/* --tune: per-block L1 matrices of the poly vectors (summed over eps), then
 * coordinate search over block weights maximising FT + mAP.  Prints the path.
 * Tuning on the evaluation set itself: docs/descriptor.md says so. */
static double tune_score(const float *const *bd, const double *w, uint32_t nb, float *dist,
                         const bench *b, fct_eval_scores *s)
{
    size_t nn = (size_t)b->n * b->n;
    for (size_t i = 0; i < nn; i++) {
        double d = 0;
        for (uint32_t k = 0; k < nb; k++) d += w[k] * bd[k][i];
        dist[i] = (float)d;
    }
    fct_eval *r = NULL;
    if (fct_eval_new(&r, dist, b->label, b->n, b->n_classes)) return -1;
    *s = r->micro;
    fct_eval_free(r);
    return s->ft + s->map;
}

static void tune(const bench *b, const float *vec, uint32_t k, float *dist)
{
    uint32_t len[32];
    const char *name[32];
    uint32_t nb = fcti_poly_blocks(len, name, 32), pe = 0;
    for (uint32_t i = 0; i < nb; i++) pe += len[i];
    size_t nn = (size_t)b->n * b->n;
    float *bd[32];
    for (uint32_t q = 0; q < nb; q++) {
        bd[q] = calloc(nn, sizeof(float));
        uint32_t o = 0;
        for (uint32_t x = 0; x < q; x++) o += len[x];
        for (uint32_t i = 0; i < b->n; i++)
            for (uint32_t j = 0; j < b->n; j++) {
                double d = 0;
                for (uint32_t e = 0; e < b->params.n_eps; e++) {
                    const float *x = vec + (size_t)i * b->stride + b->off[k] + e * pe + o;
                    const float *y = vec + (size_t)j * b->stride + b->off[k] + e * pe + o;
                    for (uint32_t t = 0; t < len[q]; t++) d += fabs((double)x[t] - y[t]);
                }
                bd[q][(size_t)i * b->n + j] = (float)d;
            }
    }
    double w[32];
    for (uint32_t q = 0; q < nb; q++) w[q] = 1;
    fct_eval_scores s;
    double best = tune_score((const float *const *)bd, w, nb, dist, b, &s);
    printf("tune start: NN %.3f FT %.3f mAP %.3f\n", s.nn, s.ft, s.map);
    static const double mult[] = {0, 0.5, 0.7, 1.4, 2};
    for (int round = 0; round < 3; round++)
        for (uint32_t q = 0; q < nb; q++)
            for (int m = 0; m < 5; m++) {
                double keep = w[q];
                w[q] = keep * mult[m];
                double sc = tune_score((const float *const *)bd, w, nb, dist, b, &s);
                if (sc > best + 1e-4) {
                    best = sc;
                    printf("tune: %s x%.1f -> NN %.3f FT %.3f ST %.3f DCG %.3f mAP %.3f  w =",
                           name[q], mult[m], s.nn, s.ft, s.st, s.dcg, s.map);
                    for (uint32_t x = 0; x < nb; x++) printf(" %.3g", w[x]);
                    printf("\n");
                } else {
                    w[q] = keep;
                }
            }
    for (uint32_t q = 0; q < nb; q++) free(bd[q]);
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, c = *(const double *)y;
    return a < c ? -1 : a > c;
}

/* A score of no models (a class of one has no other member to retrieve:
 * NaN, as facetdb eval shows '-') prints as '-'. */
static void print_score(double v)
{
    if (isnan(v)) printf("  %5s", "-");
    else printf("  %5.3f", v);
}

static void print_scores(const char *name, uint32_t dim, const char *avg, const fct_eval_scores *s)
{
    printf("%-6s %4u %-5s", name, (unsigned)dim, avg);
    const double v[6] = {s->nn, s->ft, s->st, s->em, s->dcg, s->map};
    for (int i = 0; i < 6; i++) print_score(v[i]);
    putchar('\n');
}

int main(int argc, char **argv)
{
    bench b;
    memset(&b, 0, sizeof b);
    pthread_mutex_init(&b.lock, NULL);
    fct_desc_params_default(&b.params);
    const char *kinds = "poly,d2,combo", *perturb = "all";
    int jobs = 2, per_class = 0, do_tune = 0;
    long limit = 0;
    static const struct option lo[] = {
        {"kinds", 1, 0, 'k'}, {"perturb", 1, 0, 'p'},   {"jobs", 1, 0, 'j'}, {"params", 1, 0, 'P'},
        {"limit", 1, 0, 'n'}, {"per-class", 0, 0, 'c'}, {"tune", 0, 0, 't'}, {0, 0, 0, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
        switch (c) {
        case 'k': kinds = optarg; break;
        case 'p': perturb = optarg; break;
        case 'j': jobs = atoi(optarg); break;
        case 'n': limit = atol(optarg); break;
        case 'c': per_class = 1; break;
        case 't': do_tune = 1; break;
        case 'P':
            if (fct_desc_params_parse(&b.params, optarg)) {
                fprintf(stderr, "bench: %s\n", fct_last_error());
                return 2;
            }
            break;
        default: return 2;
        }
    }
    if (argc - optind != 2 || jobs < 1 || jobs > 16) {
        fprintf(stderr, "usage: bench_descriptor FOLDER LABELS.csv [--kinds poly,d2,combo] "
                        "[--perturb all|none|rot|remesh|decimate|noise] [--jobs 2] "
                        "[--params TEXT] [--limit N] [--per-class]\n");
        return 2;
    }
    b.folder = argv[optind];
    if (read_labels(&b, argv[optind + 1])) return 1;
    if (limit > 0 && (uint32_t)limit < b.n) b.n = (uint32_t)limit;
    char *ks = strdup(kinds);
    for (char *t = strtok(ks, ","); t; t = strtok(NULL, ",")) {
        fct_desc_kind k;
        if (fct_desc_kind_parse(&k, t) || b.n_kinds == MAX_KINDS) {
            fprintf(stderr, "bench: %s\n", fct_last_error());
            return 2;
        }
        b.kinds[b.n_kinds] = k;
        b.dim[b.n_kinds] = fct_desc_dim(k, &b.params);
        b.off[b.n_kinds] = b.stride;
        b.stride += b.dim[b.n_kinds];
        b.n_kinds++;
    }
    free(ks);
    int pmask = 0;
    if (!strcmp(perturb, "all")) pmask = (1 << PERTURB_N) - 1;
    else if (strcmp(perturb, "none"))
        for (int p = 0; p < PERTURB_N; p++)
            if (strstr(perturb, p == PERTURB_ROT ? "rot" : perturb_name((perturb_kind)p)))
                pmask |= 1 << p;
    char ptext[512];
    fct_desc_params_format(ptext, sizeof ptext, &b.params);
    printf("models %u, classes %u, params %s\n", (unsigned)b.n, (unsigned)b.n_classes, ptext);

    uint32_t n = b.n;
    float *orig = malloc(sizeof(float) * n * b.stride);
    b.vec = orig;
    b.t_poly = calloc(n, sizeof(double));
    b.t_desc = calloc((size_t)n * MAX_KINDS, sizeof(double));
    b.faces = calloc(n, sizeof(uint32_t));
    double t0 = fct_time_now();
    if (run_variant(&b, -1, jobs)) return 1;
    printf("originals described in %.1f s (%d jobs)\n", fct_time_now() - t0, jobs);

    /* timings: median per model, and per 20k faces */
    double *tmp = malloc(sizeof(double) * n);
    for (uint32_t i = 0; i < n; i++) tmp[i] = b.faces[i];
    qsort(tmp, n, sizeof(double), cmp_double);
    double med_faces = tmp[n / 2];
    for (uint32_t i = 0; i < n; i++) tmp[i] = b.t_poly[i] * 1e3;
    qsort(tmp, n, sizeof(double), cmp_double);
    printf("median faces %.0f; paper polygonizations (%u eps, unused by the kinds when smooth or "
           "rule are set) median %.2f ms\n",
           med_faces, (unsigned)b.params.n_eps, tmp[n / 2]);
    for (uint32_t k = 0; k < b.n_kinds; k++) {
        double per20k = 0;
        for (uint32_t i = 0; i < n; i++) {
            tmp[i] = b.t_desc[(size_t)i * MAX_KINDS + k] * 1e3;
            per20k += tmp[i] * 20000.0 / (b.faces[i] ? b.faces[i] : 1);
        }
        qsort(tmp, n, sizeof(double), cmp_double);
        printf("descriptor %-6s median %.3f ms per model, mean %.3f ms per 20k faces\n",
               fct_desc_kind_name(b.kinds[k]), tmp[n / 2], per20k / n);
    }

    printf("\nleave-one-out (%u models)\nkind    dim avg      NN     FT     ST     E      DCG    "
           "mAP\n",
           (unsigned)n);
    float *dist = malloc(sizeof(float) * n * n);
    for (uint32_t k = 0; k < b.n_kinds; k++) {
        for (uint32_t i = 0; i < n; i++)
            for (uint32_t j = 0; j < n; j++)
                dist[(size_t)i * n + j] =
                    fct_desc_distance(b.kinds[k], orig + (size_t)i * b.stride + b.off[k],
                                      orig + (size_t)j * b.stride + b.off[k], b.dim[k]);
        fct_eval *r = NULL;
        if (fct_eval_new(&r, dist, b.label, n, b.n_classes)) {
            fprintf(stderr, "bench: %s\n", fct_last_error());
            return 1;
        }
        const char *kn = fct_desc_kind_name(b.kinds[k]);
        print_scores(kn, b.dim[k], "micro", &r->micro);
        print_scores(kn, b.dim[k], "macro", &r->macro);
        if (per_class)
            for (uint32_t cc = 0; cc < b.n_classes; cc++)
                print_scores(b.class_name[cc], r->class_size[cc], "class", &r->per_class[cc]);
        fct_eval_free(r);
        if (do_tune && b.kinds[k] == FCT_DESC_POLY) tune(&b, orig, k, dist);
    }

    if (pmask) {
        float *pert = malloc(sizeof(float) * n * b.stride);
        double same[PERTURB_N][MAX_KINDS], src[PERTURB_N][MAX_KINDS];
        for (int p = 0; p < PERTURB_N; p++) {
            if (!(pmask & (1 << p))) continue;
            b.vec = pert;
            t0 = fct_time_now();
            if (run_variant(&b, p, jobs)) return 1;
            for (uint32_t k = 0; k < b.n_kinds; k++) {
                uint32_t ns = 0, nsrc = 0;
                for (uint32_t i = 0; i < n; i++) {
                    const float *q = pert + (size_t)i * b.stride + b.off[k];
                    float best = INFINITY;
                    uint32_t bj = 0;
                    for (uint32_t j = 0; j < n; j++) {
                        float d = fct_desc_distance(
                            b.kinds[k], q, orig + (size_t)j * b.stride + b.off[k], b.dim[k]);
                        if (d < best) best = d, bj = j;
                    }
                    ns += b.label[bj] == b.label[i];
                    nsrc += bj == i;
                }
                same[p][k] = (double)ns / n;
                src[p][k] = (double)nsrc / n;
            }
            fprintf(stderr, "bench: %s copies in %.1f s\n", perturb_name((perturb_kind)p),
                    fct_time_now() - t0);
        }
        printf("\nrobustness: copy's nearest original has its class (is its source)\nkind  ");
        for (int p = 0; p < PERTURB_N; p++)
            if (pmask & (1 << p)) printf("  %-15s", perturb_name((perturb_kind)p));
        printf("\n");
        for (uint32_t k = 0; k < b.n_kinds; k++) {
            printf("%-6s", fct_desc_kind_name(b.kinds[k]));
            for (int p = 0; p < PERTURB_N; p++)
                if (pmask & (1 << p)) printf("  %.3f (%.3f)   ", same[p][k], src[p][k]);
            printf("\n");
        }
        free(pert);
    }
    free(dist);
    free(orig);
    free(tmp);
    free(b.t_poly);
    free(b.t_desc);
    free(b.faces);
    for (uint32_t i = 0; i < b.n; i++) free(b.files[i]);
    free(b.files);
    free(b.label);
    for (uint32_t cc = 0; cc < b.n_classes; cc++) free(b.class_name[cc]);
    return 0;
}
