/* facetdb query: the k stored models nearest to a mesh (or to a stored
 * model), by the descriptor parameters stored in the database. */
#include "cli.h"
#include "facet_pipeline.h"
#include "facet_render.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Answers per query: the hits and their model rows are held in memory
 * (the usage text below repeats the number). */
#define QUERY_MAX_K 100000

const char cmd_query_usage[] =
    "usage: facetdb query MESH --db DB [-k 10] [--json] [--exact] [--kind poly|d2|...]\n"
    "       facetdb query --id ID --db DB [...]\n"
    "       facetdb query --path FILE --db DB [...]\n"
    "\n"
    "Polygonize MESH with the thresholds stored in DB, compute its descriptor and\n"
    "print rank, distance, id, label and path of the k nearest stored models, and\n"
    "the time taken.  --id and --path query with a stored model's own vector.\n"
    "\n"
    "  --db DB       the database (required)\n"
    "  -k N          number of answers, 1 to 100000 (default 10)\n"
    "  --kind NAME   descriptor kind (default poly)\n"
    "  --exact       linear scan instead of the approximate index\n"
    "  --method M    auto (default: exact below 2000 vectors), exact or kdtree\n"
    "  --json        machine-readable output\n"
    "  --html PAGE   also write a self-contained HTML page: the query and its\n"
    "                nearest models as pictures (polygonized at the database's\n"
    "                first threshold) with rank, distance, label and path;\n"
    "                '-': the page on stdout, instead of the list\n";

/* A card for the model file at `path`: its picture (none, with a note, when
 * the file cannot be read or drawn) and its facts.  The PNG goes to *png. */
static void html_card(fct_html_card *c, uint8_t **png, char *note, size_t cap, const char *path,
                      double eps, int rank, double distance, const char *label)
{
    size_t len = 0;
    fct_poly_report rep;
    memset(c, 0, sizeof *c);
    *png = NULL;
    if (path && fct_render_file_png(png, &len, &rep, path, eps, 320, 240, NULL) == 0)
        snprintf(note, cap, "#P=%u C=%.2f", rep.n_polygons, rep.compression);
    else snprintf(note, cap, "no picture: %s", path ? fct_last_error() : "no file");
    *c = (fct_html_card){*png, len, rank, distance, label, path, note};
}

/* The results page: the query card, then one card per hit. */
static int write_html(const char *page, fct_db *db, const fct_desc_params *params,
                      const char *query_path, const char *query_label, const fct_db_hit *hits,
                      int n)
{
    double eps = params->n_eps ? params->eps[0] : 0.985;
    fct_html_card *cards = calloc((size_t)n + 1, sizeof *cards);
    uint8_t **pngs = calloc((size_t)n + 1, sizeof *pngs);
    char(*notes)[160] = calloc((size_t)n + 1, sizeof *notes);
    fct_db_models **rows = calloc((size_t)n + 1, sizeof *rows);
    int rc = CLI_FAIL;
    FILE *fp = NULL;
    if (!cards || !pngs || !notes || !rows) {
        cli_error("out of memory");
        goto done;
    }
    html_card(&cards[0], &pngs[0], notes[0], sizeof notes[0], query_path, eps, 0, NAN, query_label);
    for (int i = 0; i < n; i++) {
        rows[i] = cli_model_get(db, hits[i].id);
        if (!rows[i]) goto done;
        const fct_db_model *x = rows[i]->n ? &rows[i]->items[0] : NULL;
        html_card(&cards[i + 1], &pngs[i + 1], notes[i + 1], sizeof notes[i + 1],
                  x ? x->path : NULL, eps, i + 1, hits[i].distance, x ? x->label : NULL);
        cli_progress("pictures", (size_t)i + 1, (size_t)n);
    }
    fp = strcmp(page, "-") ? fopen(page, "w") : stdout;
    if (!fp) {
        cli_error("cannot write '%s': %s", page, strerror(errno));
        goto done;
    }
    int w = fct_html_results_write(fp, "facetdb query", &cards[0], cards + 1, (uint32_t)n);
    if (fp != stdout && fclose(fp) != 0 && w == 0) w = FCT_ERR_IO;
    fp = NULL;
    if (w) {
        cli_error("cannot write '%s': %s", page, fct_last_error());
        goto done;
    }
    rc = CLI_OK;
done:
    if (fp && fp != stdout) fclose(fp);
    for (int i = 0; i <= n; i++) {
        if (pngs) free(pngs[i]);
        if (rows) fct_db_models_free(rows[i]);
    }
    free(cards);
    free(pngs);
    free(notes);
    free(rows);
    return rc;
}

static int find_row(const fct_db_vectors *v, int64_t id, size_t *row)
{
    size_t lo = 0, hi = v->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (v->ids[mid] == id) {
            *row = mid;
            return 0;
        }
        if (v->ids[mid] < id) lo = mid + 1;
        else hi = mid;
    }
    return -1;
}

typedef struct query_args {
    const char *db_path, *stored_path, *kind_name, *html, *mesh_path;
    long k, id;
    int exact, json;
    fct_desc_kind kind;
    fct_db_index_opts iopts;
} query_args;

static int parse_args(query_args *a, int argc, char **argv)
{
    static const struct option longopts[] = {{"db", required_argument, NULL, 'd'},
                                             {"id", required_argument, NULL, 'i'},
                                             {"path", required_argument, NULL, 'p'},
                                             {"kind", required_argument, NULL, 'K'},
                                             {"exact", no_argument, NULL, 'x'},
                                             {"json", no_argument, NULL, 'J'},
                                             {"method", required_argument, NULL, 'M'},
                                             {"html", required_argument, NULL, 'H'},
                                             {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    a->kind_name = "poly";
    a->k = 10;
    fct_db_index_opts_default(&a->iopts);
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:k:i:p:K:xJ", longopts, NULL)) != -1) {
        switch (c) {
        case 'd': a->db_path = optarg; break;
        case 'k':
            if (cli_parse_long(optarg, 1, QUERY_MAX_K, &a->k))
                return cli_usage_error("query", "-k wants a number from 1 to %d", QUERY_MAX_K);
            break;
        case 'i':
            if (cli_parse_long(optarg, 1, 0x7fffffffffffffffL, &a->id))
                return cli_usage_error("query", "--id wants a model id");
            break;
        case 'p': a->stored_path = optarg; break;
        case 'K': a->kind_name = optarg; break;
        case 'x': a->exact = 1; break;
        case 'J': a->json = 1; break;
        case 'H': a->html = optarg; break;
        case 'M':
            if (!strcmp(optarg, "auto")) a->iopts.method = FCT_DB_METHOD_AUTO;
            else if (!strcmp(optarg, "exact")) a->iopts.method = FCT_DB_METHOD_EXACT;
            else if (!strcmp(optarg, "kdtree")) a->iopts.method = FCT_DB_METHOD_KDTREE;
            else return cli_usage_error("query", "--method is auto, exact or kdtree");
            break;
        default: return cli_option_error("query", c, argv);
        }
    }
    a->mesh_path = optind < argc ? argv[optind] : NULL;
    if (!a->db_path) return cli_usage_error("query", "--db is required");
    if (a->json && a->html && !strcmp(a->html, "-"))
        return cli_usage_error("query", "--json and --html - would both write to stdout");
    if (a->exact && a->iopts.method == FCT_DB_METHOD_KDTREE)
        return cli_usage_error("query", "--exact and --method kdtree contradict each other");
    if ((a->mesh_path != NULL) + (a->id != 0) + (a->stored_path != NULL) != 1 || optind + 1 < argc)
        return cli_usage_error("query", "give one MESH, --id or --path");
    if (fct_desc_kind_parse(&a->kind, a->kind_name))
        return cli_usage_error("query", "%s", fct_last_error());
    return CLI_OK;
}

/* What one query holds; query_free releases it. */
typedef struct query_run {
    fct_db *db;
    fct_db_index *ix;
    fct_db_hit *hits;
    int n_hits;
    fct_pipeline_model pm;
    fct_desc_params params;
    const fct_db_vectors *v;
    const float *q; /* the query vector */
    long id;        /* the stored model queried with (--id, --path), or 0 */
    const char *method;
    double t_open, t_an, t_search;
} query_run;

/* The database in one read snapshot (vectors and model rows agree,
 * whatever index commits), its parameters and the index of the kind. */
static int open_index(query_run *r, const query_args *a)
{
    double t0 = fct_time_now();
    char notice[1024];
    if (cli_open_db(&r->db, a->db_path, FCT_DB_READONLY)) return CLI_FAIL;
    if (fct_db_begin_read(r->db) || fct_db_params_get(&r->params, r->db) ||
        fct_db_index_open(&r->ix, notice, sizeof notice, r->db, a->kind, &a->iopts))
        return cli_error_last();
    if (notice[0]) fprintf(stderr, "facetdb: notice: %s\n", notice);
    r->v = fct_db_index_vectors(r->ix);
    r->t_open = fct_time_now() - t0;
    if (r->v->n == 0)
        return cli_error("database '%s' holds no '%s' vectors", a->db_path, a->kind_name);
    return CLI_OK;
}

/* The id of the stored model with --path's file, into r->id. */
static int stored_id(query_run *r, const query_args *a)
{
    char *abs = cli_stored_path(a->stored_path);
    fct_db_models *m = NULL;
    fct_db_filter f = {0, abs ? abs : a->stored_path, 0, 0};
    if (fct_db_models_new(&m, r->db, &f)) {
        free(abs);
        return cli_error_last();
    }
    r->id = m->n ? (long)m->items[0].id : 0;
    fct_db_models_free(m);
    free(abs);
    if (!r->id)
        return cli_error("database '%s' holds no model with path '%s'", a->db_path, a->stored_path);
    return CLI_OK;
}

/* The query vector: a stored model's own (--id, --path), or MESH's,
 * analysed with the database's parameters. */
static int query_vector(query_run *r, const query_args *a)
{
    r->id = a->id;
    if (a->stored_path && stored_id(r, a) != CLI_OK) return CLI_FAIL;
    if (r->id) {
        size_t row;
        if (find_row(r->v, r->id, &row))
            return cli_error("database '%s' has no model %ld with a '%s' vector", a->db_path, r->id,
                             a->kind_name);
        r->q = r->v->data + row * r->v->dim;
        return CLI_OK;
    }
    double ta = fct_time_now();
    if (fct_pipeline_analyse_file(&r->pm, a->mesh_path, &r->params, 1u << a->kind, 0))
        return cli_error_last();
    const fct_db_vector *qv = fct_pipeline_vector(&r->pm, a->kind);
    if (!qv || qv->dim != r->v->dim)
        return cli_error("the '%s' vector of '%s' does not match the database's", a->kind_name,
                         a->mesh_path);
    r->q = qv->data;
    r->t_an = fct_time_now() - ta;
    return CLI_OK;
}

static int search(query_run *r, const query_args *a)
{
    r->hits = malloc((size_t)a->k * sizeof *r->hits);
    if (!r->hits) return cli_error("out of memory");
    double ts = fct_time_now();
    fct_db_method used;
    r->n_hits = fct_db_index_search(r->hits, &used, r->ix, r->q, (uint32_t)a->k, a->exact);
    r->t_search = fct_time_now() - ts;
    if (r->n_hits < 0) return cli_error_last();
    /* What answered, not what the index was opened as: k > 250 and a
     * forest that finds too few are answered by the scan. */
    r->method = used == FCT_DB_METHOD_KDTREE ? "kd-forest" : "exact";
    return CLI_OK;
}

/* The answers as a table or JSON; nothing when the page takes stdout. */
static int print_hits(const query_run *r, const query_args *a)
{
    const int json = a->json, text = !json && !(a->html && !strcmp(a->html, "-"));
    if (json) {
        printf("{\"query\":");
        if (a->mesh_path) cli_json_string(stdout, a->mesh_path);
        else printf("{\"id\":%ld}", r->id);
        printf(",\"kind\":\"%s\",\"method\":\"%s\",\"models\":%zu,\"open_ms\":", a->kind_name,
               r->method, r->v->n);
        cli_json_number(stdout, r->t_open * 1e3);
        printf(",\"analyse_ms\":");
        cli_json_number(stdout, r->t_an * 1e3);
        printf(",\"search_ms\":");
        cli_json_number(stdout, r->t_search * 1e3);
        printf(",\"results\":[");
    } else if (text) {
        printf("%4s  %10s  %6s  %-12s  %s\n", "rank", "distance", "id", "label", "path");
    }
    for (int i = 0; i < r->n_hits; i++) {
        const fct_db_hit *h = &r->hits[i];
        fct_db_models *m = cli_model_get(r->db, h->id);
        if (!m) return CLI_FAIL;
        const fct_db_model *x = m->n ? &m->items[0] : NULL;
        if (json) {
            printf("%s{\"rank\":%d,\"distance\":", i ? "," : "", i + 1);
            cli_json_number(stdout, h->distance);
            printf(",\"id\":%lld,\"path\":", (long long)h->id);
            cli_json_string(stdout, x ? x->path : NULL);
            printf(",\"label\":");
            cli_json_string(stdout, x ? x->label : NULL);
            printf("}");
        } else if (text) {
            char qp[8192], ql[512];
            printf("%4d  %10.6g  %6lld  %-12s  %s\n", i + 1, h->distance, (long long)h->id,
                   cli_quoted(ql, sizeof ql, x ? x->label : NULL),
                   x ? cli_quoted(qp, sizeof qp, x->path) : "?");
        }
        fct_db_models_free(m);
    }
    if (json) printf("]}\n");
    else if (text)
        printf("%d nearest of %zu models by '%s' (%s): open %.1f ms, analysis %.1f ms, "
               "search %.3f ms\n",
               r->n_hits, r->v->n, a->kind_name, r->method, r->t_open * 1e3, r->t_an * 1e3,
               r->t_search * 1e3);
    return CLI_OK;
}

/* The --html page.  A stored query model shows its own file and label
 * (hits and misses are then marked by label). */
static int write_page(const query_run *r, const query_args *a)
{
    fct_db_models *qm = r->id ? cli_model_get(r->db, r->id) : NULL;
    const fct_db_model *qx = qm && qm->n ? &qm->items[0] : NULL;
    int hr = write_html(a->html, r->db, &r->params, qx ? qx->path : a->mesh_path,
                        qx ? qx->label : NULL, r->hits, r->n_hits);
    fct_db_models_free(qm);
    return hr;
}

static void query_free(query_run *r)
{
    free(r->hits);
    fct_pipeline_release(&r->pm);
    fct_db_index_free(r->ix);
    if (r->db) fct_db_commit(r->db);
    fct_db_free(r->db);
}

int cmd_query(int argc, char **argv)
{
    query_args a;
    int rc = parse_args(&a, argc, argv);
    if (rc != CLI_OK) return rc;
    query_run r;
    memset(&r, 0, sizeof r);
    rc = CLI_FAIL;
    if (open_index(&r, &a) != CLI_OK || query_vector(&r, &a) != CLI_OK ||
        search(&r, &a) != CLI_OK || print_hits(&r, &a) != CLI_OK)
        goto done;
    if (a.html && write_page(&r, &a) != CLI_OK) goto done;
    rc = CLI_OK;
done:
    query_free(&r);
    return rc;
}
