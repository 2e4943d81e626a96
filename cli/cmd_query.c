/* facetdb query: the k stored models nearest to a mesh (or to a stored
 * model), by the descriptor parameters stored in the database. */
#include "cli.h"
#include "facet_render.h"
#include "facet_pipeline.h"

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
    else
        snprintf(note, cap, "no picture: %s", path ? fct_last_error() : "no file");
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
    char (*notes)[160] = calloc((size_t)n + 1, sizeof *notes);
    fct_db_models **rows = calloc((size_t)n + 1, sizeof *rows);
    int rc = CLI_FAIL;
    FILE *fp = NULL;
    if (!cards || !pngs || !notes || !rows) {
        cli_error("out of memory");
        goto done;
    }
    html_card(&cards[0], &pngs[0], notes[0], sizeof notes[0], query_path, eps, 0, NAN,
              query_label);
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

int cmd_query(int argc, char **argv)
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
    const char *db_path = NULL, *stored_path = NULL, *kind_name = "poly", *html = NULL;
    long k = 10, id = 0;
    int exact = 0, json = 0, c;
    fct_db_index_opts iopts;
    fct_db_index_opts_default(&iopts);
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:k:i:p:K:xJ", longopts, NULL)) != -1) {
        switch (c) {
        case 'd': db_path = optarg; break;
        case 'k':
            if (cli_parse_long(optarg, 1, QUERY_MAX_K, &k))
                return cli_usage_error("query", "-k wants a number from 1 to %d", QUERY_MAX_K);
            break;
        case 'i':
            if (cli_parse_long(optarg, 1, 0x7fffffffffffffffL, &id))
                return cli_usage_error("query", "--id wants a model id");
            break;
        case 'p': stored_path = optarg; break;
        case 'K': kind_name = optarg; break;
        case 'x': exact = 1; break;
        case 'J': json = 1; break;
        case 'H': html = optarg; break;
        case 'M':
            if (!strcmp(optarg, "auto")) iopts.method = FCT_DB_METHOD_AUTO;
            else if (!strcmp(optarg, "exact")) iopts.method = FCT_DB_METHOD_EXACT;
            else if (!strcmp(optarg, "kdtree")) iopts.method = FCT_DB_METHOD_KDTREE;
            else return cli_usage_error("query", "--method is auto, exact or kdtree");
            break;
        default: return cli_option_error("query", c, argv);
        }
    }
    const char *mesh_path = optind < argc ? argv[optind] : NULL;
    if (!db_path) return cli_usage_error("query", "--db is required");
    if (json && html && !strcmp(html, "-"))
        return cli_usage_error("query", "--json and --html - would both write to stdout");
    if (exact && iopts.method == FCT_DB_METHOD_KDTREE) /* it used to scan silently */
        return cli_usage_error("query", "--exact and --method kdtree contradict each other");
    if ((mesh_path != NULL) + (id != 0) + (stored_path != NULL) != 1 || optind + 1 < argc)
        return cli_usage_error("query", "give one MESH, --id or --path");
    fct_desc_kind kind;
    if (fct_desc_kind_parse(&kind, kind_name)) return cli_usage_error("query", "%s", fct_last_error());

    int rc = CLI_FAIL;
    fct_db *db = NULL;
    fct_db_index *ix = NULL;
    fct_db_hit *hits = NULL;
    fct_pipeline_model pm;
    memset(&pm, 0, sizeof pm);
    char notice[1024];
    fct_desc_params params;
    double t0 = fct_time_now(), t_open = 0, t_an = 0, t_search = 0;
    if (cli_open_db(&db, db_path, FCT_DB_READONLY)) goto done;
    /* One snapshot for vectors and model rows, whatever index commits. */
    if (fct_db_begin_read(db) || fct_db_params_get(&params, db) ||
        fct_db_index_open(&ix, notice, sizeof notice, db, kind, &iopts)) {
        cli_error_last();
        goto done;
    }
    if (notice[0]) fprintf(stderr, "facetdb: notice: %s\n", notice);
    const fct_db_vectors *v = fct_db_index_vectors(ix);
    t_open = fct_time_now() - t0;
    if (v->n == 0) {
        cli_error("database '%s' holds no '%s' vectors", db_path, kind_name);
        goto done;
    }
    const float *q = NULL;
    if (stored_path) {
        char *abs = cli_stored_path(stored_path);
        fct_db_models *m = NULL;
        fct_db_filter f = {0, abs ? abs : stored_path, 0, 0};
        if (fct_db_models_new(&m, db, &f)) {
            free(abs);
            cli_error_last();
            goto done;
        }
        id = m->n ? (long)m->items[0].id : 0;
        fct_db_models_free(m);
        free(abs);
        if (!id) {
            cli_error("database '%s' holds no model with path '%s'", db_path, stored_path);
            goto done;
        }
    }
    if (id) {
        size_t row;
        if (find_row(v, id, &row)) {
            cli_error("database '%s' has no model %ld with a '%s' vector", db_path, id, kind_name);
            goto done;
        }
        q = v->data + row * v->dim;
    } else {
        double ta = fct_time_now();
        if (fct_pipeline_analyse_file(&pm, mesh_path, &params, 1u << kind, 0)) {
            cli_error_last();
            goto done;
        }
        const fct_db_vector *qv = fct_pipeline_vector(&pm, kind);
        if (!qv || qv->dim != v->dim) {
            cli_error("the '%s' vector of '%s' does not match the database's", kind_name,
                      mesh_path);
            goto done;
        }
        q = qv->data;
        t_an = fct_time_now() - ta;
    }
    hits = malloc((size_t)k * sizeof *hits);
    if (!hits) {
        cli_error("out of memory");
        goto done;
    }
    double ts = fct_time_now();
    fct_db_method used;
    int n = fct_db_index_search(hits, &used, ix, q, (uint32_t)k, exact);
    t_search = fct_time_now() - ts;
    if (n < 0) {
        cli_error_last();
        goto done;
    }
    /* What answered, not what the index was opened as: k > 250 and a
     * forest that finds too few are answered by the scan. */
    const char *method = used == FCT_DB_METHOD_KDTREE ? "kd-forest" : "exact";
    /* With the page on stdout the page is all that goes there. */
    const int text = !json && !(html && !strcmp(html, "-"));
    if (json) {
        printf("{\"query\":");
        if (mesh_path)
            cli_json_string(stdout, mesh_path);
        else
            printf("{\"id\":%ld}", id);
        printf(",\"kind\":\"%s\",\"method\":\"%s\",\"models\":%zu,\"open_ms\":", kind_name, method,
               v->n);
        cli_json_number(stdout, t_open * 1e3);
        printf(",\"analyse_ms\":");
        cli_json_number(stdout, t_an * 1e3);
        printf(",\"search_ms\":");
        cli_json_number(stdout, t_search * 1e3);
        printf(",\"results\":[");
    } else if (text) {
        printf("%4s  %10s  %6s  %-12s  %s\n", "rank", "distance", "id", "label", "path");
    }
    for (int i = 0; i < n; i++) {
        fct_db_models *m = cli_model_get(db, hits[i].id);
        if (!m) goto done;
        const fct_db_model *x = m->n ? &m->items[0] : NULL;
        if (json) {
            printf("%s{\"rank\":%d,\"distance\":", i ? "," : "", i + 1);
            cli_json_number(stdout, hits[i].distance);
            printf(",\"id\":%lld,\"path\":", (long long)hits[i].id);
            cli_json_string(stdout, x ? x->path : NULL);
            printf(",\"label\":");
            cli_json_string(stdout, x ? x->label : NULL);
            printf("}");
        } else if (text) {
            char qp[8192], ql[512];
            printf("%4d  %10.6g  %6lld  %-12s  %s\n", i + 1, hits[i].distance,
                   (long long)hits[i].id, cli_quoted(ql, sizeof ql, x ? x->label : NULL),
                   x ? cli_quoted(qp, sizeof qp, x->path) : "?");
        }
        fct_db_models_free(m);
    }
    if (json)
        printf("]}\n");
    else if (text)
        printf("%d nearest of %zu models by '%s' (%s): open %.1f ms, analysis %.1f ms, "
               "search %.3f ms\n",
               n, v->n, kind_name, method, t_open * 1e3, t_an * 1e3, t_search * 1e3);
    if (html) {
        /* A stored query model shows its own file and label (hits and
         * misses are then marked by label). */
        fct_db_models *qm = id ? cli_model_get(db, id) : NULL;
        const fct_db_model *qx = qm && qm->n ? &qm->items[0] : NULL;
        int hr = write_html(html, db, &params, qx ? qx->path : mesh_path, qx ? qx->label : NULL,
                            hits, n);
        fct_db_models_free(qm);
        if (hr != CLI_OK) goto done;
    }
    rc = CLI_OK;
done:
    free(hits);
    fct_pipeline_release(&pm);
    fct_db_index_free(ix);
    if (db) fct_db_commit(db);
    fct_db_free(db);
    return rc;
}
