/* facetdb synth: a labelled sample collection of parametric shapes in a
 * handful of classes, with varied proportions, tessellations and poses
 * (rotation, scale, translation, vertex/face order), written as OFF files
 * plus labels.csv.  Deterministic for a seed. */
#include "cli.h"
#include "facet_engine.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char cmd_synth_usage[] =
    "usage: facetdb synth DIR [--count N] [--seed S] [--classes box,sphere,...]\n"
    "\n"
    "Write N (default 60) meshes DIR/<class>_<n>.off in the classes box, sphere,\n"
    "cylinder, cone, torus, table (a top and four legs) and dumbbell (two spheres\n"
    "and a bar), with random proportions, tessellations and poses, and\n"
    "DIR/labels.csv ('file,class') for facetdb index --labels.\n"
    "\n"
    "  --count N        number of models (spread evenly over the classes)\n"
    "  --seed S         random seed (default 1): same seed, same files\n"
    "  --classes LIST   comma-separated subset of the classes\n";

static const char *const class_names[] = {"box",   "sphere", "cylinder", "cone",
                                          "torus", "table",  "dumbbell"};
#define N_CLASSES (sizeof class_names / sizeof class_names[0])

static double uni(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * fct_rand_unit(s); }
static uint32_t uni_u(uint64_t *s, uint32_t lo, uint32_t hi)
{
    return lo + (uint32_t)(fct_rand_next(s) % (hi - lo + 1));
}

/* Concatenate meshes (each moved by its offset) into one mesh of triangles. */
static int merge(fct_mesh **out, fct_mesh **parts, const double (*offset)[3], int n)
{
    uint32_t nv = 0, nt = 0;
    for (int i = 0; i < n; i++) {
        nv += parts[i]->n_vertices;
        nt += parts[i]->n_triangles;
    }
    double *pos = malloc((size_t)nv * 3 * sizeof *pos);
    uint32_t *idx = malloc((size_t)nt * 3 * sizeof *idx);
    int st = FCT_ERR_NOMEM;
    if (pos && idx) {
        uint32_t v0 = 0, t0 = 0;
        for (int i = 0; i < n; i++) {
            const fct_mesh *m = parts[i];
            for (uint32_t v = 0; v < m->n_vertices; v++)
                for (int j = 0; j < 3; j++)
                    pos[3 * (v0 + v) + j] = m->positions[3 * v + j] + offset[i][j];
            for (uint32_t t = 0; t < 3 * m->n_triangles; t++)
                idx[3 * t0 + t] = m->triangles[t] + v0;
            v0 += m->n_vertices;
            t0 += m->n_triangles;
        }
        st = fct_mesh_new_copy(out, nv, pos, nt, NULL, idx, NULL);
    } else {
        fct_error_set(FCT_ERR_NOMEM, "out of memory");
    }
    free(pos);
    free(idx);
    return st;
}

static int make_shape(fct_mesh **out, int cls, uint64_t *s)
{
    const char *name = class_names[cls];
    if (!strcmp(name, "box"))
        return fct_gen_box(out, uni(s, 0.5, 2), uni(s, 0.5, 2), uni(s, 0.5, 2), uni_u(s, 1, 6));
    if (!strcmp(name, "sphere"))
        return fct_gen_sphere(out, uni(s, 0.5, 1.5), uni_u(s, 8, 24), uni_u(s, 12, 40));
    if (!strcmp(name, "cylinder"))
        return fct_gen_cylinder(out, uni(s, 0.3, 1), uni(s, 1, 3), uni_u(s, 12, 48),
                                uni_u(s, 1, 8));
    if (!strcmp(name, "cone"))
        return fct_gen_cone(out, uni(s, 0.4, 1.2), uni(s, 0.8, 2.5), uni_u(s, 12, 48),
                            uni_u(s, 1, 8));
    if (!strcmp(name, "torus")) {
        double R = uni(s, 1, 2);
        return fct_gen_torus(out, R, R * uni(s, 0.15, 0.45), uni_u(s, 16, 48), uni_u(s, 8, 24));
    }
    fct_mesh *parts[5] = {NULL};
    double off[5][3] = {{0}};
    int n = 0, st = 0;
    if (!strcmp(name, "table")) {
        double w = uni(s, 1.5, 3), d = uni(s, 0.8, 1.6), h = uni(s, 0.7, 1.2);
        double top = uni(s, 0.05, 0.12), leg = uni(s, 0.06, 0.15);
        uint32_t t = uni_u(s, 1, 3);
        st = fct_gen_box(&parts[n++], w, d, top, t);
        off[0][2] = h / 2;
        for (int i = 0; !st && i < 4; i++) {
            st = fct_gen_box(&parts[n], leg, leg, h - top, t);
            off[n][0] = (i & 1 ? 1 : -1) * (w / 2 - leg);
            off[n][1] = (i & 2 ? 1 : -1) * (d / 2 - leg);
            off[n][2] = -top / 2;
            n++;
        }
    } else { /* dumbbell */
        double r = uni(s, 0.3, 0.6), len = uni(s, 1.5, 3), bar = r * uni(s, 0.2, 0.4);
        uint32_t st_ = uni_u(s, 8, 16), sl = uni_u(s, 12, 24);
        st = fct_gen_sphere(&parts[n++], r, st_, sl);
        off[0][2] = -len / 2;
        if (!st) st = fct_gen_sphere(&parts[n++], r, st_, sl);
        off[1][2] = len / 2;
        if (!st) st = fct_gen_cylinder(&parts[n++], bar, len - 1.6 * r, sl, 2);
    }
    if (!st) st = merge(out, parts, (const double(*)[3])off, n);
    for (int i = 0; i < n; i++) fct_mesh_free(parts[i]);
    return st;
}

/* A random pose: rotation about a random axis, scale, translation. */
static void random_pose(fct_mesh *m, uint64_t *s)
{
    double axis[3] = {uni(s, -1, 1), uni(s, -1, 1), uni(s, -1, 1)}, R[9];
    if (fabs(axis[0]) + fabs(axis[1]) + fabs(axis[2]) < 1e-3) axis[2] = 1;
    fct_rotation_axis_angle(R, axis, uni(s, 0, 2 * M_PI));
    double t[3] = {uni(s, -5, 5), uni(s, -5, 5), uni(s, -5, 5)};
    fct_mesh_transform(m, R, uni(s, 0.5, 3), t);
}

/* mkdir -p: create `dir` and any missing parents (errno set on failure). */
static int make_dirs(const char *dir)
{
    char buf[4096];
    size_t n = strlen(dir);
    if (n == 0 || n >= sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(buf, dir, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != '\0') continue;
        char c = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
        buf[i] = c;
    }
    return 0;
}

/* --classes: use[i] set for each class named in the comma-separated
 * `list`.  Returns CLI_OK, or CLI_USAGE naming an unknown class. */
static int parse_classes(int *use, const char *list)
{
    for (size_t i = 0; i < N_CLASSES; i++) use[i] = 0;
    char *copy = strdup(list), *save = NULL;
    for (char *tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        size_t i = 0;
        while (i < N_CLASSES && strcmp(class_names[i], tok)) i++;
        if (i == N_CLASSES) {
            int r = cli_usage_error("synth", "unknown class '%s'", tok);
            free(copy);
            return r;
        }
        use[i] = 1;
    }
    free(copy);
    return CLI_OK;
}

/* Write `count` models of the chosen classes (model i of classes[i %
 * n_use]) to dir, and their rows to the open labels file csv; path is
 * scratch of plen bytes. */
static int write_models(const char *dir, FILE *csv, char *path, size_t plen, long count, long seed,
                        const int *classes, int n_use)
{
    uint64_t s = (uint64_t)seed * 0x9E3779B97F4A7C15ull + 12345;
    int rc = CLI_OK;
    for (long i = 0; i < count && rc == CLI_OK; i++) {
        int cls = classes[i % n_use];
        fct_mesh *m = NULL;
        char file[64];
        snprintf(file, sizeof file, "%s_%03ld.off", class_names[cls], i);
        snprintf(path, plen, "%s/%s", dir, file);
        if (make_shape(&m, cls, &s) || fct_mesh_shuffle(m, fct_rand_next(&s))) {
            rc = cli_error_last();
        } else {
            random_pose(m, &s);
            if (fct_mesh_write(path, m, NULL)) rc = cli_error_last();
        }
        fct_mesh_free(m);
        cli_csv_field(csv, file);
        fprintf(csv, ",%s\n", class_names[cls]);
        cli_progress("synth", (size_t)i + 1, (size_t)count);
    }
    return rc;
}

int cmd_synth(int argc, char **argv)
{
    static const struct option longopts[] = {{"count", required_argument, NULL, 'n'},
                                             {"seed", required_argument, NULL, 's'},
                                             {"classes", required_argument, NULL, 'c'},
                                             {NULL, 0, NULL, 0}};
    long count = 60, seed = 1;
    int use[N_CLASSES], n_use = 0, c;
    for (size_t i = 0; i < N_CLASSES; i++) use[i] = 1;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":n:s:c:", longopts, NULL)) != -1) {
        switch (c) {
        case 'n':
            if (cli_parse_long(optarg, 1, 1000000, &count))
                return cli_usage_error("synth", "--count wants a number from 1 to 1000000");
            break;
        case 's':
            if (cli_parse_long(optarg, 0, 0x7fffffffffffffffL, &seed))
                return cli_usage_error("synth", "--seed wants a non-negative number");
            break;
        case 'c':
            if ((c = parse_classes(use, optarg)) != CLI_OK) return c;
            break;
        default: return cli_option_error("synth", c, argv);
        }
    }
    if (optind != argc - 1) return cli_usage_error("synth", "give one output folder");
    const char *dir = argv[optind];
    int classes[N_CLASSES];
    for (size_t i = 0; i < N_CLASSES; i++)
        if (use[i]) classes[n_use++] = (int)i;
    if (n_use == 0) return cli_usage_error("synth", "no class chosen");
    if (make_dirs(dir) != 0)
        return cli_error("cannot create folder '%s': %s", dir, strerror(errno));
    size_t plen = strlen(dir) + 64;
    char *path = malloc(plen);
    snprintf(path, plen, "%s/labels.csv", dir);
    FILE *csv = fopen(path, "w");
    if (!csv) {
        int r = cli_error("cannot write '%s': %s", path, strerror(errno));
        free(path);
        return r;
    }
    fprintf(csv, "file,class\n");
    int rc = write_models(dir, csv, path, plen, count, seed, classes, n_use);
    if (fclose(csv) != 0 && rc == CLI_OK) rc = cli_error("cannot write labels.csv in '%s'", dir);
    free(path);
    long n_cls = count < n_use ? count : n_use; /* model i is of class i % n_use */
    if (rc == CLI_OK)
        printf("wrote %ld model%s in %ld class%s and labels.csv to %s\n", count,
               count == 1 ? "" : "s", n_cls, n_cls == 1 ? "" : "es", dir);
    return rc;
}
