/* facetdb info: summary of a shape database and of its index files. */
#include "cli.h"
#include "facet_pipeline.h"

#include <getopt.h>
#include <string.h>
#include <sys/stat.h>

const char cmd_info_usage[] =
    "usage: facetdb info --db DB [--json] [--check]\n"
    "\n"
    "Schema version, generation, counts of models, labels, polygons and vectors,\n"
    "the stored thresholds and descriptor parameters, and the index files.\n"
    "  --check   also run SQLite's integrity check (reads the whole file); exit 1\n"
    "            when it fails\n";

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
    int ok = 1;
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
    if (json) {
        printf("{\"path\":");
        cli_json_string(stdout, db_path);
        printf(",\"schema_version\":%d,\"generation\":%lld,\"models\":%lld,\"labelled\":%lld,"
               "\"classes\":%lld,\"polygons\":%lld,\"vectors\":%lld,\"bytes\":%lld,\"params\":",
               in.schema_version, (long long)in.generation, (long long)in.n_models,
               (long long)in.n_labelled, (long long)in.n_classes, (long long)in.n_polygons,
               (long long)in.n_vectors, (long long)in.file_bytes);
        cli_json_string(stdout, in.has_params ? in.params_text : NULL);
        if (check) printf(",\"integrity\":%s", ok ? "true" : "false");
        printf(",\"index_files\":{");
    } else {
        printf("database      %s\n", db_path);
        printf("schema        %d (facetdb %s)\n", in.schema_version, FCT_VERSION_STRING);
        printf("generation    %lld\n", (long long)in.generation);
        if (check) printf("integrity     %s\n", ok ? "ok" : "FAILED");
        printf("models        %lld (%lld labelled, %lld classes)\n", (long long)in.n_models,
               (long long)in.n_labelled, (long long)in.n_classes);
        printf("polygons      %lld\n", (long long)in.n_polygons);
        printf("vectors       %lld\n", (long long)in.n_vectors);
        printf("size          %.1f MB\n", (double)in.file_bytes / 1e6);
        if (in.has_params) {
            printf("eps          ");
            for (uint32_t i = 0; i < in.params.n_eps; i++) printf(" %g", in.params.eps[i]);
            printf("\nparameters    %s\n", in.params_text);
        }
    }
    fct_desc_kind kinds[FCT_PIPELINE_MAX_KINDS];
    uint32_t nk = fct_pipeline_kinds(kinds, FCT_PIPELINE_MAX_KINDS);
    /* A file present is not a file in use: a stale or damaged one is
     * rebuilt by the next kd-tree query (info used to call it "present"). */
    static const char *const state_word[] = {"missing", "current", "stale", "bad"};
    /* Each model has a vector of every kind: below this a query scans. */
    fct_db_index_opts io;
    fct_db_index_opts_default(&io);
    const uint32_t exact_below = io.exact_below;
    fct_db_file_state state[FCT_PIPELINE_MAX_KINDS];
    char why[FCT_PIPELINE_MAX_KINDS][256];
    int64_t size[FCT_PIPELINE_MAX_KINDS];
    for (uint32_t k = 0; k < nk; k++) {
        char file[4200];
        struct stat sb;
        size[k] = -1;
        if (fct_db_index_file(file, sizeof file, db_path, kinds[k]) ||
            fct_db_index_file_state(&state[k], why[k], sizeof why[k], db, kinds[k])) {
            fct_db_free(db);
            return cli_error_last();
        }
        if (state[k] != FCT_DB_FILE_MISSING && stat(file, &sb) == 0) size[k] = sb.st_size;
    }
    for (uint32_t k = 0; json && k < nk; k++) {
        printf("%s\"%s\":", k ? "," : "", fct_desc_kind_name(kinds[k]));
        if (size[k] >= 0) printf("%lld", (long long)size[k]);
        else printf("null");
    }
    if (json) printf("},\"index_state\":{");
    for (uint32_t k = 0; k < nk; k++) {
        const char *name = fct_desc_kind_name(kinds[k]);
        if (json)
            printf("%s\"%s\":\"%s\"", k ? "," : "", name, state_word[state[k]]);
        else if (state[k] == FCT_DB_FILE_MISSING && in.n_models < exact_below)
            printf("index %-7s exact scan (fewer than %u models; no index file)\n", name,
                   exact_below);
        else if (state[k] == FCT_DB_FILE_MISSING)
            printf("index %-7s kd-forest file missing: the next query builds it\n", name);
        else if (state[k] == FCT_DB_FILE_CURRENT)
            printf("index %-7s kd-forest file present and current\n", name);
        else
            printf("index %-7s kd-forest file %s: the next kd-tree query rebuilds it\n", name,
                   why[k]);
    }
    if (json) printf("}}\n");
    fct_db_commit(db);
    fct_db_free(db);
    return ok ? CLI_OK : CLI_FAIL;
}
