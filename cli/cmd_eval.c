/* facetdb eval: leave-one-out retrieval scores (Princeton Shape Benchmark
 * measures, fct_eval_new) over the labelled models of a database. */
#include "cli.h"
#include "facet_pipeline.h"
#include "facet_render.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char cmd_eval_usage[] =
    "usage: facetdb eval --db DB [--kind poly|d2|combo|all] [--json]\n"
    "                    [--matrix FILE.bin --cla FILE.cla] [--html PAGE]\n"
    "\n"
    "Leave-one-out over every labelled model that has a vector of the kind: each\n"
    "model queries all the others by the kind's distance (L1).  Prints Nearest\n"
    "Neighbour, First and Second Tier, E-measure (top 32, or all N-1 others when\n"
    "fewer), normalised DCG and mAP\n"
    "with the Princeton Shape Benchmark's definitions, averaged over queries\n"
    "(micro), over classes (macro) and per class.  Classes of one model are not\n"
    "queries: their rows show '-' (null in JSON) and neither average counts them\n"
    "(micro is the mean over the models of classes of two or more, the size of\n"
    "its row and \"queries\" in JSON, macro the mean of those classes' means).\n"
    "  --kind K          descriptor kind, or 'all' (default) for every stored kind\n"
    "  --json            machine-readable output\n"
    "  --matrix FILE     write the N x N distance matrix (float32, psbTable's binary\n"
    "                    format; rows in model id order); needs a single --kind\n"
    "  --cla FILE        write the PSB class file (model ids are database ids)\n"
    "  --html PAGE       write a self-contained HTML page: the per-class table\n"
    "                    and, for each class, its first model with its 6 nearest\n"
    "                    models as pictures (polygonized at the database's first\n"
    "                    eps; hits green, misses red).  With --kind all the page\n"
    "                    is of the first kind evaluated (poly when it has\n"
    "                    labelled vectors), one page only.  '-': the page on\n"
    "                    stdout, instead of the tables\n";

/* The labelled rows of v, their classes renumbered 0..n_classes-1. */
typedef struct eval_set {
    uint32_t n, n_classes;
    size_t *row;        /* rows of v */
    uint32_t *label;    /* compact class ids */
    uint32_t *ids;      /* database ids (for the .cla) */
    const char **names; /* n_classes names, borrowed from v */
} eval_set;

static void set_free(eval_set *s)
{
    free(s->row);
    free(s->label);
    free(s->ids);
    free(s->names);
}

static int set_build(eval_set *s, const fct_db_vectors *v)
{
    memset(s, 0, sizeof *s);
    uint32_t *map = malloc(sizeof(uint32_t) * (v->n_labels ? v->n_labels : 1));
    s->row = malloc(sizeof(size_t) * (v->n ? v->n : 1));
    s->label = malloc(sizeof(uint32_t) * (v->n ? v->n : 1));
    s->ids = malloc(sizeof(uint32_t) * (v->n ? v->n : 1));
    s->names = malloc(sizeof(char *) * (v->n_labels ? v->n_labels : 1));
    if (!map || !s->row || !s->label || !s->ids || !s->names) {
        free(map);
        return fct_error_set(FCT_ERR_NOMEM, "eval: out of memory");
    }
    for (uint32_t c = 0; c < v->n_labels; c++) map[c] = FCT_NONE;
    for (size_t i = 0; i < v->n; i++) {
        uint32_t c = v->labels[i];
        if (c == FCT_NONE || c >= v->n_labels) continue;
        if (map[c] == FCT_NONE) {
            map[c] = s->n_classes;
            s->names[s->n_classes++] = v->label_names[c];
        }
        s->row[s->n] = i;
        s->label[s->n] = map[c];
        s->ids[s->n] = (uint32_t)v->ids[i];
        s->n++;
    }
    free(map);
    return FCT_OK;
}

static void json_scores(const char *key, const fct_eval_scores *s)
{
    const char *names[6] = {"nn", "ft", "st", "e", "dcg", "map"};
    const double vals[6] = {s->nn, s->ft, s->st, s->em, s->dcg, s->map};
    printf("\"%s\":{", key);
    for (int i = 0; i < 6; i++) {
        printf("%s\"%s\":", i ? "," : "", names[i]);
        cli_json_number(stdout, vals[i]);
    }
    printf("}");
}

/* The queries of r (the models of classes of two or more, which the micro
 * mean is over); *classes gets the number of those classes. */
static uint32_t eval_queries(const fct_eval *r, uint32_t *classes)
{
    uint32_t q = 0, c2 = 0;
    for (uint32_t c = 0; c < r->n_classes; c++)
        if (r->class_size[c] > 1) q += r->class_size[c], c2++;
    if (classes) *classes = c2;
    return q;
}

/* A score to three decimals; '-' for NaN, the score of a class of one model,
 * which was never a query (0.000 would read as a class that missed). */
static void score_cell(char *buf, size_t cap, double v)
{
    if (isnan(v)) snprintf(buf, cap, "-");
    else snprintf(buf, cap, "%.3f", v);
}

static void text_scores(const char *name, int size, const fct_eval_scores *s)
{
    if (size >= 0) printf("%-14s %5d", name, size);
    else printf("%-14s %5s", name, "");
    const double v[6] = {s->nn, s->ft, s->st, s->em, s->dcg, s->map};
    for (int k = 0; k < 6; k++) {
        char b[32];
        score_cell(b, sizeof b, v[k]);
        printf("  %-*s", k < 5 ? 5 : 0, b); /* no blanks at the end of the line */
    }
    printf("\n");
}

enum { PAGE_K = 6, PAGE_COLS = 8 };

/* The page's table cells: one row per class, then the micro and macro
 * means; cells[] points into cellbuf.  Returns the number of rows. */
static uint32_t page_table(const char **cells, char (*cellbuf)[32], const fct_eval *res,
                           const char *const *class_names)
{
    uint32_t nc = res->n_classes, nrows = 0;
    for (uint32_t c = 0; c < nc + 2; c++) {
        const fct_eval_scores *s = c < nc    ? &res->per_class[c]
                                   : c == nc ? &res->micro
                                             : &res->macro;
        char(*b)[32] = cellbuf + (size_t)nrows * PAGE_COLS;
        snprintf(b[0], 32, "%s", c < nc ? class_names[c] : c == nc ? "all (micro)" : "all (macro)");
        snprintf(b[1], 32, "%u",
                 c < nc    ? res->class_size[c]
                 : c == nc ? eval_queries(res, NULL)
                           : res->n_models);
        const double v[6] = {s->nn, s->ft, s->st, s->em, s->dcg, s->map};
        for (int k = 0; k < 6; k++) score_cell(b[2 + k], 32, v[k]);
        for (int k = 0; k < PAGE_COLS; k++) cells[(size_t)nrows * PAGE_COLS + k] = b[k];
        nrows++;
    }
    return nrows;
}

/* order[0 .. min(m, PAGE_K)) = the PAGE_K models nearest to q (ties by
 * index) among the n - 1 others, by a partial selection sort; returns that
 * count. */
static uint32_t nearest_of(uint32_t *order, uint32_t q, uint32_t n, const float *dist)
{
    uint32_t m = 0;
    for (uint32_t i = 0; i < n; i++)
        if (i != q) order[m++] = i;
    uint32_t kk = m < PAGE_K ? m : PAGE_K;
    for (uint32_t a = 0; a < kk; a++)
        for (uint32_t b = a + 1; b < m; b++) {
            float da = dist[(size_t)q * n + order[a]], db = dist[(size_t)q * n + order[b]];
            if (db < da || (db == da && order[b] < order[a])) {
                uint32_t t = order[a];
                order[a] = order[b];
                order[b] = t;
            }
        }
    return kk;
}

/* The --html page: the per-class table and, for each class, its first model
 * as the query beside its PAGE_K nearest models (hits green, misses red).
 * n models with their file paths and compact class ids labels[i] in
 * [0, res->n_classes), the n x n distance matrix dist (row = query); `eps`
 * is the database's first threshold.  Returns CLI_OK or prints the error. */
static int eval_write_html(const char *page, uint32_t n, const char *const *paths,
                           const uint32_t *labels, const char *const *class_names,
                           const float *dist, const fct_eval *res, double eps, const char *title)
{
    static const char *const cols[PAGE_COLS] = {"class", "models", "NN",  "FT",
                                                "ST",    "E",      "DCG", "mAP"};
    const uint32_t K = PAGE_K, COLS = PAGE_COLS, nc = res->n_classes;
    char(*cellbuf)[32] = calloc((size_t)(nc + 2) * COLS, sizeof *cellbuf);
    const char **cells = calloc((size_t)(nc + 2) * COLS, sizeof *cells);
    fct_html_row *rows = calloc(nc ? nc : 1, sizeof *rows);
    fct_html_card *cards = calloc((size_t)(nc ? nc : 1) * (K + 1), sizeof *cards);
    uint8_t **pngs = calloc((size_t)(nc ? nc : 1) * (K + 1), sizeof *pngs);
    char(*notes)[160] = calloc((size_t)(nc ? nc : 1) * (K + 1), sizeof *notes);
    uint32_t *order = malloc(sizeof *order * (n ? n : 1));
    int rc = CLI_FAIL;
    if (!cellbuf || !cells || !rows || !cards || !pngs || !notes || !order) {
        cli_error("out of memory");
        goto done;
    }
    uint32_t nrows = page_table(cells, cellbuf, res, class_names);
    /* One query row per class: its first model and the K nearest others. */
    uint32_t nr = 0;
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t q = 0;
        while (q < n && labels[q] != c) q++;
        if (q == n) continue;
        uint32_t kk = nearest_of(order, q, n, dist);
        fct_html_card *cq = cards + (size_t)nr * (K + 1);
        uint8_t **pq = pngs + (size_t)nr * (K + 1);
        char(*nq)[160] = notes + (size_t)nr * (K + 1);
        for (uint32_t j = 0; j <= kk; j++) {
            uint32_t id = j == 0 ? q : order[j - 1];
            size_t len = 0;
            fct_poly_report rep;
            if (fct_render_file_png(&pq[j], &len, &rep, paths[id], eps, 240, 180, NULL) == 0)
                snprintf(nq[j], 160, "#P=%u C=%.2f", rep.n_polygons, rep.compression);
            else snprintf(nq[j], 160, "no picture: %s", fct_last_error());
            cq[j] = (fct_html_card){pq[j],
                                    len,
                                    (int)j,
                                    j ? dist[(size_t)q * n + id] : NAN,
                                    class_names[labels[id]],
                                    paths[id],
                                    nq[j]};
        }
        rows[nr++] = (fct_html_row){class_names[c], &cq[0], &cq[1], kk};
    }
    FILE *fp = strcmp(page, "-") ? fopen(page, "w") : stdout;
    if (!fp) {
        cli_error("cannot write '%s': %s", page, strerror(errno));
        goto done;
    }
    int w = fct_html_eval_write(fp, title, COLS, cols, nrows, cells, rows, nr);
    if (fp != stdout && fclose(fp) != 0 && w == 0) w = FCT_ERR_IO;
    if (w) {
        cli_error("cannot write '%s': %s", page, fct_last_error());
        goto done;
    }
    rc = CLI_OK;
done:
    if (pngs)
        for (size_t i = 0; i < (size_t)(nc ? nc : 1) * (K + 1); i++) free(pngs[i]);
    free(cellbuf);
    free(cells);
    free(rows);
    free(cards);
    free(pngs);
    free(notes);
    free(order);
    return rc;
}

/* The --html page of one evaluated kind: looks up every model's file path
 * (fct_db_models_new, ordered by id) and the first threshold, then renders.
 * Cost: one pass over the models table plus a polygonization and render of
 * each class's query and its K nearest models. */
static int eval_html_kind(const char *page, fct_db *db, const eval_set *s, const float *dist,
                          const fct_eval *r, const char *kind_name)
{
    fct_db_models *m = NULL;
    fct_desc_params params;
    const char **paths = NULL;
    int rc = CLI_FAIL;
    double eps = 0.985;
    if (fct_db_params_get(&params, db) == 0 && params.n_eps) eps = params.eps[0];
    if (fct_db_models_new(&m, db, NULL)) return cli_error_last();
    paths = malloc(sizeof *paths * (s->n ? s->n : 1));
    if (!paths) {
        rc = cli_error("eval: out of memory");
        goto done;
    }
    for (uint32_t i = 0; i < s->n; i++) {
        size_t lo = 0, hi = m->n;
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;
            if (m->items[mid].id < (int64_t)s->ids[i]) lo = mid + 1;
            else hi = mid;
        }
        paths[i] = lo < m->n && m->items[lo].id == (int64_t)s->ids[i] ? m->items[lo].path : NULL;
        if (!paths[i]) {
            rc = cli_error("eval: model %u has a vector but no models row", (unsigned)s->ids[i]);
            goto done;
        }
    }
    char title[96];
    snprintf(title, sizeof title, "facetdb eval: %s", kind_name);
    rc = eval_write_html(page, s->n, paths, s->label, s->names, dist, r, eps, title);
done:
    free(paths);
    fct_db_models_free(m);
    return rc;
}

/* The leave-one-out distance matrix of the set's vectors (n x n, row =
 * query), into a new array; NULL after printing the error. */
static float *distance_matrix(const eval_set *s, const fct_db_vectors *v, fct_desc_kind kind)
{
    float *dist = malloc(sizeof(float) * (size_t)s->n * s->n);
    if (!dist) {
        cli_error("eval: out of memory for a %u x %u matrix", (unsigned)s->n, (unsigned)s->n);
        return NULL;
    }
    for (uint32_t i = 0; i < s->n; i++) {
        const float *a = v->data + s->row[i] * v->dim;
        dist[(size_t)i * s->n + i] = 0;
        for (uint32_t j = i + 1; j < s->n; j++) {
            float d = fct_desc_distance(kind, a, v->data + s->row[j] * v->dim, v->dim);
            dist[(size_t)i * s->n + j] = dist[(size_t)j * s->n + i] = d;
        }
    }
    return dist;
}

/* One kind's scores: as a JSON object (json > 0) or a table (json 0). */
static void print_kind(int json, int first, const char *kn, const fct_db_vectors *v,
                       const eval_set *s, const fct_eval *r)
{
    uint32_t scored, queries = eval_queries(r, &scored);
    if (json > 0) {
        printf("%s{\"kind\":\"%s\",\"version\":%u,\"dim\":%u,\"models\":%u,\"queries\":%u,"
               "\"classes\":%u,",
               first ? "" : ",", kn, (unsigned)v->version, (unsigned)v->dim, (unsigned)s->n,
               (unsigned)queries, (unsigned)s->n_classes);
        json_scores("micro", &r->micro);
        printf(",");
        json_scores("macro", &r->macro);
        printf(",\"per_class\":[");
        for (uint32_t c = 0; c < s->n_classes; c++) {
            printf("%s{\"class\":", c ? "," : "");
            cli_json_string(stdout, s->names[c]);
            printf(",\"size\":%u,", (unsigned)r->class_size[c]);
            json_scores("scores", &r->per_class[c]);
            printf("}");
        }
        printf("]}");
    } else if (json == 0) {
        if (!first) printf("\n");
        printf("kind %s (version %u, dim %u): %u labelled models, %u classes", kn,
               (unsigned)v->version, (unsigned)v->dim, (unsigned)s->n, (unsigned)s->n_classes);
        if (scored < s->n_classes)
            printf(" (%u of one model, not scored)", (unsigned)(s->n_classes - scored));
        printf("\n");
        printf("%-14s %5s  %-5s  %-5s  %-5s  %-5s  %-5s  %-5s\n", "", "size", "NN", "FT", "ST", "E",
               "DCG", "mAP");
        text_scores("micro", (int)queries, &r->micro);
        text_scores("macro", -1, &r->macro);
        for (uint32_t c = 0; c < s->n_classes; c++)
            text_scores(s->names[c], (int)r->class_size[c], &r->per_class[c]);
    }
}

/* Evaluate one kind; prints its table (json: as JSON; -1: not at all, the
 * HTML page has stdout).  Returns CLI_OK, CLI_FAIL, or -1 when the kind has
 * no labelled vectors (skipped with --kind all). */
static int eval_kind(fct_db *db, fct_desc_kind kind, int json, int first, const char *matrix,
                     const char *cla, const char *html, int required)
{
    fct_db_vectors *v = NULL;
    eval_set s;
    float *dist = NULL;
    fct_eval *r = NULL;
    int rc = CLI_FAIL;
    memset(&s, 0, sizeof s);
    if (fct_db_vectors_new(&v, db, kind)) return cli_error_last();
    if (set_build(&s, v)) {
        cli_error_last();
        goto done;
    }
    if (s.n < 2) {
        rc = -1;
        if (required)
            rc = cli_error("eval: database has %u labelled models with a '%s' vector; need two",
                           (unsigned)s.n, fct_desc_kind_name(kind));
        goto done;
    }
    if (s.n > 30000) {
        rc = cli_error("eval: %u models make a distance matrix too large for leave-one-out",
                       (unsigned)s.n);
        goto done;
    }
    if (!(dist = distance_matrix(&s, v, kind))) goto done;
    if (fct_eval_new(&r, dist, s.label, s.n, s.n_classes) ||
        (matrix && fct_eval_write_matrix(matrix, dist, s.n)) ||
        (cla && fct_eval_write_cla(cla, s.label, s.n, s.n_classes, s.names, s.ids))) {
        cli_error_last();
        goto done;
    }
    const char *kn = fct_desc_kind_name(kind);
    print_kind(json, first, kn, v, &s, r);
    if (html && (rc = eval_html_kind(html, db, &s, dist, r, kn)) != CLI_OK) goto done;
    rc = CLI_OK;
done:
    fct_eval_free(r);
    free(dist);
    set_free(&s);
    fct_db_vectors_free(v);
    return rc;
}

int cmd_eval(int argc, char **argv)
{
    static const struct option longopts[] = {{"db", required_argument, NULL, 'd'},
                                             {"kind", required_argument, NULL, 'k'},
                                             {"json", no_argument, NULL, 'J'},
                                             {"matrix", required_argument, NULL, 'm'},
                                             {"cla", required_argument, NULL, 'c'},
                                             {"html", required_argument, NULL, 'H'},
                                             {NULL, 0, NULL, 0}};
    const char *db_path = NULL, *kind_name = "all", *matrix = NULL, *cla = NULL, *html = NULL;
    int json = 0, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:k:J", longopts, NULL)) != -1) {
        switch (c) {
        case 'd': db_path = optarg; break;
        case 'k': kind_name = optarg; break;
        case 'J': json = 1; break;
        case 'm': matrix = optarg; break;
        case 'c': cla = optarg; break;
        case 'H': html = optarg; break;
        default: return cli_option_error("eval", c, argv);
        }
    }
    if (optind < argc) return cli_usage_error("eval", "unexpected argument '%s'", argv[optind]);
    if (!db_path) return cli_usage_error("eval", "--db is required");
    fct_desc_kind kinds[FCT_PIPELINE_MAX_KINDS];
    uint32_t nk;
    int all = !strcmp(kind_name, "all");
    if (all) {
        nk = fct_pipeline_kinds(kinds, FCT_PIPELINE_MAX_KINDS);
    } else {
        if (fct_desc_kind_parse(&kinds[0], kind_name))
            return cli_usage_error("eval", "%s", fct_last_error());
        nk = 1;
    }
    if (json && html && !strcmp(html, "-"))
        return cli_usage_error("eval", "--json and --html - would both write to stdout");
    if ((matrix || cla) && all)
        return cli_usage_error("eval", "--matrix and --cla need a single --kind");
    fct_db *db = NULL;
    if (cli_open_db(&db, db_path, FCT_DB_READONLY)) return CLI_FAIL;
    if (fct_db_begin_read(db)) {
        fct_db_free(db);
        return cli_error_last();
    }
    int rc = CLI_OK, done_any = 0;
    if (json) printf("{\"db\":"), cli_json_string(stdout, db_path), printf(",\"kinds\":[");
    for (uint32_t k = 0; k < nk && rc == CLI_OK; k++) {
        /* --html: the page of the first kind that has labelled vectors. */
        /* With the page on stdout the page is all that goes there. */
        int mode = html && !strcmp(html, "-") ? -1 : json;
        int r = eval_kind(db, kinds[k], mode, !done_any, matrix, cla, done_any ? NULL : html, !all);
        if (r == CLI_OK) done_any = 1;
        else if (r != -1) rc = r;
    }
    if (json) printf("]}\n");
    if (rc == CLI_OK && !done_any)
        rc = cli_error("eval: no labelled models with descriptor vectors in '%s'", db_path);
    fct_db_free(db);
    return rc;
}
