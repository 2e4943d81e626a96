/* Leave-one-out retrieval scores with the Princeton Shape Benchmark's
 * definitions (psbTable), and writers for its distance matrix and .cla
 * class file. */
#include "desc_internal.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define EM_TOP 32

typedef struct ranked {
    float d;
    uint32_t j;
} ranked;

static int cmp_ranked(const void *x, const void *y)
{
    const ranked *a = x, *b = y;
    if (a->d != b->d) return a->d < b->d ? -1 : 1;
    return a->j < b->j ? -1 : a->j > b->j;
}

static void scores_add(fct_eval_scores *s, const fct_eval_scores *q, double w)
{
    s->nn += w * q->nn;
    s->ft += w * q->ft;
    s->st += w * q->st;
    s->em += w * q->em;
    s->dcg += w * q->dcg;
    s->map += w * q->map;
}

/* Scores of one query whose class holds `rel` other models; hit[k] tells
 * whether the model at rank k (0-based) is in the query's class. */
static void query_scores(fct_eval_scores *q, const unsigned char *hit, uint32_t m, uint32_t rel)
{
    uint32_t hits = 0, ft = 0, st = 0, em = 0;
    double dcg = 0, ap = 0;
    for (uint32_t k = 0; k < m; k++) {
        if (!hit[k]) continue;
        hits++;
        if (k < rel) ft++;
        if (k < 2 * rel) st++;
        if (k < EM_TOP) em++;
        dcg += k == 0 ? 1.0 : 1.0 / log2((double)(k + 1));
        ap += (double)hits / (k + 1);
    }
    double ideal = 1;
    for (uint32_t k = 1; k < rel; k++) ideal += 1.0 / log2((double)(k + 1));
    q->nn = m > 0 && hit[0] ? 1 : 0;
    q->ft = (double)ft / rel;
    q->st = (double)st / rel;
    /* Precision over what the first 32 retrieved really are: all m = n - 1
     * others when there are fewer, as psbTable's calcEF (kPosition) does; a
     * fixed 32 would cap P of a perfect ranking at m / 32. */
    uint32_t top = m < EM_TOP ? m : EM_TOP;
    double P = top ? (double)em / top : 0, R = (double)em / rel;
    q->em = em ? 2.0 / (1.0 / P + 1.0 / R) : 0;
    q->dcg = dcg / ideal;
    q->map = ap / rel;
}

int fct_eval_new(fct_eval **out, const float *dist, const uint32_t *labels, uint32_t n,
                 uint32_t n_classes)
{
    *out = NULL;
    if (!dist || !labels || n < 2 || n_classes == 0)
        return fct_error_set(FCT_ERR_INVALID, "eval: need at least 2 labelled models");
    for (uint32_t i = 0; i < n; i++)
        if (labels[i] >= n_classes)
            return fct_error_set(FCT_ERR_INVALID, "eval: model %u has class %u of %u", (unsigned)i,
                                 (unsigned)labels[i], (unsigned)n_classes);
    int rc = FCT_OK;
    fct_eval *r = calloc(1, sizeof *r);
    ranked *rk = malloc(sizeof *rk * n);
    unsigned char *hit = malloc(n);
    if (!r || !rk || !hit) goto nomem;
    r->n_models = n;
    r->n_classes = n_classes;
    r->per_class = calloc(n_classes, sizeof *r->per_class);
    r->class_size = calloc(n_classes, sizeof *r->class_size);
    r->nearest = malloc(sizeof *r->nearest * n);
    if (!r->per_class || !r->class_size || !r->nearest) goto nomem;
    for (uint32_t i = 0; i < n; i++) r->class_size[labels[i]]++;
    uint32_t n_queries = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t m = 0;
        for (uint32_t j = 0; j < n; j++) {
            if (j == i) continue;
            float d = dist[(size_t)i * n + j];
            rk[m].d = isnan(d) ? INFINITY : d;
            rk[m].j = j;
            m++;
        }
        qsort(rk, m, sizeof *rk, cmp_ranked);
        r->nearest[i] = rk[0].j;
        uint32_t rel = r->class_size[labels[i]] - 1;
        if (rel == 0) continue; /* a class of one model is not a query */
        for (uint32_t k = 0; k < m; k++) hit[k] = labels[rk[k].j] == labels[i];
        fct_eval_scores q;
        query_scores(&q, hit, m, rel);
        scores_add(&r->micro, &q, 1);
        scores_add(&r->per_class[labels[i]], &q, 1.0 / r->class_size[labels[i]]);
        n_queries++;
    }
    if (n_queries == 0) {
        rc = fct_error_set(FCT_ERR_INVALID, "eval: no class holds two models");
        goto done;
    }
    /* A class of one model has no query, so no score: NaN, not the 0 of a
     * class that was asked and missed (and NaN in a mean would show). */
    for (uint32_t c = 0; c < n_classes; c++)
        if (r->class_size[c] < 2) r->per_class[c] = (fct_eval_scores){NAN, NAN, NAN, NAN, NAN, NAN};
    fct_eval_scores z = {0, 0, 0, 0, 0, 0};
    scores_add(&z, &r->micro, 1.0 / n_queries);
    r->micro = z;
    uint32_t n_used = 0;
    for (uint32_t c = 0; c < n_classes; c++) n_used += r->class_size[c] > 1;
    for (uint32_t c = 0; c < n_classes; c++)
        if (r->class_size[c] > 1) scores_add(&r->macro, &r->per_class[c], 1.0 / n_used);
    goto done;
nomem:
    rc = fct_error_set(FCT_ERR_NOMEM, "eval: out of memory");
done:
    free(rk);
    free(hit);
    if (rc) fct_eval_free(r);
    else *out = r;
    return rc;
}

void fct_eval_free(fct_eval *r)
{
    if (!r) return;
    free(r->per_class);
    free(r->class_size);
    free(r->nearest);
    free(r);
}

int fct_eval_write_matrix(const char *path, const float *dist, uint32_t n)
{
    if (!path || !*path) return fct_error_set(FCT_ERR_INVALID, "matrix: no path given");
    FILE *fp = fopen(path, "wb");
    if (!fp) return fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    size_t nn = (size_t)n * n;
    size_t w = fwrite(dist, sizeof(float), nn, fp);
    int bad = w != nn;
    if (fclose(fp) != 0) bad = 1;
    if (bad) return fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    return FCT_OK;
}

/* Class c's name as the file holds it: blanks as '_' (the format splits
 * lines at blanks), NULL or "" as class<c>.  Caller frees. */
static char *cla_name(const char *const *class_names, uint32_t c)
{
    const char *s = class_names ? class_names[c] : NULL;
    char *out;
    if (s && *s) {
        if (!(out = strdup(s))) return NULL;
        for (char *q = out; *q; q++)
            if (strchr(" \t\n\r\v\f", *q)) *q = '_';
    } else {
        if (!(out = malloc(16))) return NULL;
        snprintf(out, 16, "class%u", (unsigned)c);
    }
    return out;
}

static int name_taken(char *const *names, uint32_t n, const char *s)
{
    for (uint32_t i = 0; i < n; i++)
        if (names[i] && !strcmp(names[i], s)) return 1;
    return 0;
}

int fct_eval_write_cla(const char *path, const uint32_t *labels, uint32_t n, uint32_t n_classes,
                       const char *const *class_names, const uint32_t *ids)
{
    if (!path || !*path) return fct_error_set(FCT_ERR_INVALID, "cla: no path given");
    for (uint32_t i = 0; i < n; i++)
        if (labels[i] >= n_classes)
            return fct_error_set(FCT_ERR_INVALID, "cla: model %u has class %u of %u", (unsigned)i,
                                 (unsigned)labels[i], (unsigned)n_classes);
    /* Names must stay apart once written: "a b" and "a_b", or an unnamed
     * class 1 and one named class1, would read back as one name.  A later
     * class that meets an earlier name (as written, or as given) gets
     * _<c> until it is unique: O(classes^2) compares, classes are few. */
    int st = FCT_OK;
    FILE *fp = NULL;
    char **names = calloc(n_classes ? n_classes : 1, sizeof *names);
    char **given = calloc(n_classes ? n_classes : 1, sizeof *given);
    if (!names || !given) {
        st = fct_error_set(FCT_ERR_NOMEM, "out of memory writing '%s'", path);
        goto done;
    }
    for (uint32_t c = 0; c < n_classes; c++)
        if (!(given[c] = cla_name(class_names, c))) {
            st = fct_error_set(FCT_ERR_NOMEM, "out of memory writing '%s'", path);
            goto done;
        }
    for (uint32_t c = 0; c < n_classes; c++) {
        char *nm = strdup(given[c]);
        while (nm && (name_taken(names, c, nm) ||
                      (strcmp(nm, given[c]) && name_taken(given, n_classes, nm)))) {
            size_t len = strlen(nm) + 16;
            char *longer = malloc(len);
            if (longer) snprintf(longer, len, "%s_%u", nm, (unsigned)c);
            free(nm);
            nm = longer;
        }
        if (!(names[c] = nm)) {
            st = fct_error_set(FCT_ERR_NOMEM, "out of memory writing '%s'", path);
            goto done;
        }
    }
    if (!(fp = fopen(path, "w"))) {
        st = fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
        goto done;
    }
    fprintf(fp, "PSB 1\n%u %u\n", (unsigned)n_classes, (unsigned)n);
    for (uint32_t c = 0; c < n_classes; c++) {
        uint32_t cnt = 0;
        for (uint32_t i = 0; i < n; i++) cnt += labels[i] == c;
        fprintf(fp, "\n%s 0 %u\n", names[c], (unsigned)cnt);
        for (uint32_t i = 0; i < n; i++)
            if (labels[i] == c) fprintf(fp, "%u\n", (unsigned)(ids ? ids[i] : i));
    }
    int bad = ferror(fp);
    if (fclose(fp) != 0) bad = 1;
    fp = NULL;
    if (bad) st = fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
done:
    if (fp) fclose(fp);
    for (uint32_t c = 0; c < n_classes; c++) {
        if (names) free(names[c]);
        if (given) free(given[c]);
    }
    free(names);
    free(given);
    return st;
}
