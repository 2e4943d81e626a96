/* facetdb info: summary of a shape database and of its index files. */
#include "cli.h"
#include "facet_pipeline.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char cmd_info_usage[] =
    "usage: facetdb info --db DB [--json] [--check]\n"
    "\n"
    "Schema version, generation, counts of models, labels, polygons and vectors,\n"
    "the stored thresholds and descriptor parameters, and the index files.\n"
    "  --check   also run SQLite's integrity check (reads the whole file); exit 1\n"
    "            when it fails\n";

/* The summary's first lines: the database's facts and settings. */
static void print_facts(const char *db_path, const fct_db_info *in, int json, int check, int ok)
{
    if (json) {
        printf("{\"path\":");
        cli_json_string(stdout, db_path);
        printf(",\"schema_version\":%d,\"generation\":%lld,\"models\":%lld,\"labelled\":%lld,"
               "\"classes\":%lld,\"polygons\":%lld,\"vectors\":%lld,\"bytes\":%lld,\"params\":",
               in->schema_version, (long long)in->generation, (long long)in->n_models,
               (long long)in->n_labelled, (long long)in->n_classes, (long long)in->n_polygons,
               (long long)in->n_vectors, (long long)in->file_bytes);
        cli_json_string(stdout, in->has_params ? in->params_text : NULL);
        if (check) printf(",\"integrity\":%s", ok ? "true" : "false");
        printf(",\"index_files\":{");
        return;
    }
    printf("database      %s\n", db_path);
    printf("schema        %d (facetdb %s)\n", in->schema_version, fct_version());
    printf("generation    %lld\n", (long long)in->generation);
    if (check) printf("integrity     %s\n", ok ? "ok" : "FAILED");
    printf("models        %lld (%lld labelled, %lld classes)\n", (long long)in->n_models,
           (long long)in->n_labelled, (long long)in->n_classes);
    printf("polygons      %lld\n", (long long)in->n_polygons);
    printf("vectors       %lld\n", (long long)in->n_vectors);
    printf("size          %.1f MB\n", (double)in->file_bytes / 1e6);
    if (in->has_params) {
        printf("eps          ");
        for (uint32_t i = 0; i < in->params.n_eps; i++) printf(" %g", in->params.eps[i]);
        printf("\nparameters    %s\n", in->params_text);
    }
}

/* The index file of every kind: what a query would find in it. */
typedef struct index_files {
    uint32_t nk;
    fct_desc_kind kinds[FCT_PIPELINE_MAX_KINDS];
    fct_db_file_state state[FCT_PIPELINE_MAX_KINDS];
    char why[FCT_PIPELINE_MAX_KINDS][256];
    int64_t size[FCT_PIPELINE_MAX_KINDS]; /* bytes, -1 when missing */
} index_files;

static int read_index_files(index_files *f, fct_db *db, const char *db_path)
{
    f->nk = fct_pipeline_kinds(f->kinds, FCT_PIPELINE_MAX_KINDS);
    for (uint32_t k = 0; k < f->nk; k++) {
        char file[4200];
        struct stat sb;
        f->size[k] = -1;
        if (fct_db_index_file(file, sizeof file, db_path, f->kinds[k]) ||
            fct_db_index_file_state(&f->state[k], f->why[k], sizeof f->why[k], db, f->kinds[k]))
            return cli_error_last();
        if (f->state[k] != FCT_DB_FILE_MISSING && stat(file, &sb) == 0) f->size[k] = sb.st_size;
    }
    return CLI_OK;
}

static void print_index_files(const index_files *f, int64_t n_models, int json)
{
    /* A file present is not a file in use: a stale or damaged one is
     * rebuilt by the next kd-tree query. */
    static const char *const state_word[] = {"missing", "current", "stale", "bad"};
    /* Each model has a vector of every kind: below this a query scans. */
    fct_db_index_opts io;
    fct_db_index_opts_default(&io);
    const uint32_t exact_below = io.exact_below;
    for (uint32_t k = 0; json && k < f->nk; k++) {
        printf("%s\"%s\":", k ? "," : "", fct_desc_kind_name(f->kinds[k]));
        if (f->size[k] >= 0) printf("%lld", (long long)f->size[k]);
        else printf("null");
    }
    if (json) printf("},\"index_state\":{");
    for (uint32_t k = 0; k < f->nk; k++) {
        const char *name = fct_desc_kind_name(f->kinds[k]);
        fct_db_file_state st = f->state[k];
        if (json) printf("%s\"%s\":\"%s\"", k ? "," : "", name, state_word[st]);
        else if (st == FCT_DB_FILE_MISSING && n_models < exact_below)
            printf("index %-7s exact scan (fewer than %u models; no index file)\n", name,
                   exact_below);
        else if (st == FCT_DB_FILE_MISSING)
            printf("index %-7s kd-forest file missing: the next query builds it\n", name);
        else if (st == FCT_DB_FILE_CURRENT)
            printf("index %-7s kd-forest file present and current\n", name);
        else
            printf("index %-7s kd-forest file %s: the next kd-tree query rebuilds it\n", name,
                   f->why[k]);
    }
    if (json) printf("}}\n");
}

int cmd_info(int argc, char **argv)
{
    static const struct option longopts[] = {{"db", required_argument, NULL, 'd'},
                                             {"json", no_argument, NULL, 'J'},
                                             {"check", no_argument, NULL, 'C'},
                                             {NULL, 0, NULL, 0}};
    const char *db_path = NULL;
    int json = 0, check = 0, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:J", longopts, NULL)) != -1) {
        if (c == 'd') db_path = optarg;
        else if (c == 'J') json = 1;
        else if (c == 'C') check = 1;
        else return cli_option_error("info", c, argv);
    }
    if (!db_path) return cli_usage_error("info", "--db is required");
    fct_db *db = NULL;
    fct_db_info in;
    if (cli_open_db(&db, db_path, FCT_DB_READONLY)) return CLI_FAIL;
    /* The check first: on a damaged file the summary below fails, and the
     * check is what tells where the damage is. */
    int ok = 1, rc = CLI_FAIL;
    if (fct_db_begin_read(db)) {
        fct_db_free(db);
        return cli_error_last();
    }
    if (check && fct_db_check(db) != 0) {
        ok = 0;
        cli_error_last();
    }
    if (fct_db_info_get(&in, db)) {
        fct_db_free(db);
        return ok ? cli_error_last() : CLI_FAIL;
    }
    print_facts(db_path, &in, json, check, ok);
    index_files *f = calloc(1, sizeof *f);
    if (!f) {
        rc = cli_error("out of memory");
    } else if (read_index_files(f, db, db_path) == CLI_OK) {
        print_index_files(f, in.n_models, json);
        fct_db_commit(db);
        rc = ok ? CLI_OK : CLI_FAIL;
    }
    free(f);
    fct_db_free(db);
    return rc;
}
