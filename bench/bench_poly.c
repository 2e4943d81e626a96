/* bench_poly: speed and memory of the polygonization.
 *
 *   bench_poly [--sizes 100000,1000000,4000000] [--eps 0.985] [--data DIR]
 *              [--reps N] [--tmp DIR] [--fresh-memory] [--plot OUT.svg]
 *
 * For each size: a bumpy sphere (curved, with low-amplitude waves so regions
 * are realistic) and a plain UV sphere of about that many triangles; then
 * the real meshes under DIR (default $FCT_SHARED_DATA or ../shared/data);
 * then, for the sizes >= 1M, the file-to-file pipeline on a binary PLY
 * (read, half-edges, polygonize, bridge, write); last a flat plate with
 * 2500-40000 square holes (bridging).  Each case runs in a forked
 * child so its peak RSS is its own.  Reported: half-edge build, the four
 * phases (ms), grow+boundary+fit+place in ns per triangle, triangles per
 * second, peak RSS in bytes per triangle, and under each mesh the time of a
 * bare breadth-first traversal of the same regions (the floor under region
 * growing, timed in a second child).  Targets, single thread: phases
 * <= 50 ns/triangle; 1M-triangle binary PLY file to file <= 0.3 s; peak
 * memory <= 150 B per input triangle. */
#include "facet_engine.h"
#include "facet_render.h"

#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct result {
    double t_cpu; /* thread CPU time of fct_poly_new (robust on a loaded machine) */
    double t_he, t_grow, t_boundary, t_fit, t_place, t_total;
    double t_bfs; /* bare_bfs over the same regions: the traversal's floor */
    uint32_t tris, polys;
    int ok;
} result;

static double eps_opt = 0.985;
static int reps = 1;
static int floor_pass; /* set: polygonize() also times bare_bfs (see run_case) */

/* Sphere of ~n triangles (2 * slices * (stacks - 1), slices = 2 stacks). */
static int make_sphere(fct_mesh **m, size_t n, int bumpy)
{
    uint32_t st = (uint32_t)sqrt((double)n / 4.0);
    if (st < 4) st = 4;
    int rc = fct_gen_sphere(m, 1.0, st, 2 * st);
    if (rc || !bumpy) return rc;
    for (uint32_t v = 0; v < (*m)->n_vertices; v++) {
        double *p = (*m)->positions + 3 * (size_t)v;
        double th = atan2(p[1], p[0]), ph = acos(fmax(-1.0, fmin(1.0, p[2])));
        double f = 1.0 + 0.04 * sin(7 * th) * sin(5 * ph) + 0.02 * cos(13 * th + 3 * ph);
        p[0] *= f, p[1] *= f, p[2] *= f;
    }
    return 0;
}

/* The floor under region growing: a breadth-first traversal of the regions
 * already found (each triangle's region known: no geometry, no test, no
 * sums, no boundary), branch-free, the fastest form of such a loop.
 * Growth must do at least this much on the same mesh.  region: n_triangles
 * ids; lab and queue: scratch of n_triangles + 1.  Returns seconds. */
static double bare_bfs(const fct_mesh *m, const fct_halfedge *he, const uint32_t *region,
                       uint32_t *lab, uint32_t *queue)
{
    const uint32_t *twins = fct_halfedge_twins(he);
    const uint32_t nt = m->n_triangles;
    double t0 = fct_time_now();
    memset(lab, 0xff, (size_t)nt * sizeof *lab);
    uint32_t tail = 0;
    for (uint32_t s = 0; s < nt; s++) {
        if (lab[s] != FCT_NONE) continue;
        uint32_t r = region[s], head = tail;
        lab[s] = r;
        queue[tail++] = s;
        while (head < tail) {
            uint32_t t = queue[head++];
            for (uint32_t k = 0; k < 3; k++) {
                uint32_t tw = twins[3 * t + k];
                uint32_t u = tw == FCT_NONE ? t : fct_halfedge_face(tw);
                uint32_t lu = lab[u], join = (lu == FCT_NONE) & (region[u] == r);
                lab[u] = lu ^ ((lu ^ r) & (0u - join));
                queue[tail] = u;
                tail += join;
            }
        }
    }
    double t = fct_time_now() - t0;
    return tail == nt ? t : -1.0; /* every triangle once, or the regions were not connected */
}

static int polygonize(const fct_mesh *m, result *r)
{
    fct_halfedge *he = NULL;
    fct_polygonization *p = NULL;
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = eps_opt;
    memset(r, 0, sizeof *r);
    r->t_grow = r->t_boundary = r->t_fit = r->t_place = r->t_he = r->t_cpu = r->t_bfs = INFINITY;
    /* Only on the floor pass: its arrays would raise the peak RSS. */
    uint32_t *region = NULL, *lab = NULL, *queue = NULL;
    int rc = -1;
    for (int k = 0; k < reps; k++) {
        double t0 = fct_time_now();
        if (fct_halfedge_new(&he, m)) goto done;
        double t1 = fct_time_now(), c1 = cpu_now();
        if (fct_poly_new(&p, m, he, &o)) goto done;
        r->t_cpu = fmin(r->t_cpu, cpu_now() - c1);
        fct_poly_report rep;
        fct_poly_report_get(&rep, p);
        r->t_he = fmin(r->t_he, t1 - t0);
        r->t_grow = fmin(r->t_grow, rep.t_grow);
        r->t_boundary = fmin(r->t_boundary, rep.t_boundary);
        r->t_fit = fmin(r->t_fit, rep.t_fit);
        r->t_place = fmin(r->t_place, rep.t_place);
        r->polys = rep.n_polygons;
        if (!floor_pass) {
            fct_poly_free(p);
            p = NULL;
            fct_halfedge_free(he);
            he = NULL;
            continue;
        }
        if (!region && !(region = malloc(((size_t)m->n_triangles + 1) * sizeof *region))) goto done;
        fct_poly_view v;
        fct_poly_view_get(&v, p);
        memcpy(region, v.tri_region, (size_t)m->n_triangles * sizeof *region);
        fct_poly_free(p);
        p = NULL;
        if (!lab) lab = malloc(((size_t)m->n_triangles + 1) * sizeof *lab);
        if (!queue) queue = malloc(((size_t)m->n_triangles + 1) * sizeof *queue);
        if (!lab || !queue) goto done;
        double tb = bare_bfs(m, he, region, lab, queue);
        if (tb < 0) goto done;
        r->t_bfs = fmin(r->t_bfs, tb);
        fct_halfedge_free(he);
        he = NULL;
    }
    r->tris = m->n_triangles;
    r->ok = 1;
    rc = 0;
done:
    fct_poly_free(p);
    fct_halfedge_free(he);
    free(region);
    free(lab);
    free(queue);
    return rc;
}

static void print_row(const char *name, const result *r, long rss_kb)
{
    double ph = r->t_grow + r->t_boundary + r->t_fit + r->t_place;
    printf("%-30s %9u %7u %7.1f %7.1f %6.1f %6.1f %6.1f %7.1f %7.1f %7.2f %7.1f\n", name, r->tris,
           r->polys, 1e3 * r->t_he, 1e3 * r->t_grow, 1e3 * r->t_boundary, 1e3 * r->t_fit,
           1e3 * r->t_place, 1e9 * ph / r->tris, 1e9 * r->t_cpu / r->tris, r->tris / ph / 1e6,
           rss_kb * 1024.0 / r->tris);
    if (r->t_bfs > 0 && isfinite(r->t_bfs)) /* 0: no floor pass */
        printf("%-30s bare BFS over the same regions: %.1f ns/tri\n", "", 1e9 * r->t_bfs / r->tris);
    if (r->t_total > 0) printf("%-30s total %.3f s file to file\n", "", r->t_total);
    fflush(stdout);
}

/* Run fn(arg) in a child; it writes a result through a pipe. */
typedef int (*case_fn)(const void *arg, result *r);

/* Points of the time plot (--plot): triangles and CPU seconds per case. */
static double plot_faces[64], plot_secs[64];
static uint32_t plot_n;

/* Run fn(arg) in a child (so its peak RSS is its own): 0 and *r, *rss_kb
 * filled, or -1. */
static int run_child(case_fn fn, const void *arg, result *r, long *rss_kb)
{
    int fd[2];
    if (pipe(fd)) return -1;
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        memset(r, 0, sizeof *r);
        if (fn(arg, r)) r->ok = 0;
        ssize_t w = write(fd[1], r, sizeof *r);
        _exit(w == (ssize_t)sizeof *r ? 0 : 1);
    }
    close(fd[1]);
    memset(r, 0, sizeof *r);
    ssize_t n = read(fd[0], r, sizeof *r);
    close(fd[0]);
    int status;
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    if (wait4(pid, &status, 0, &ru) < 0 || n != (ssize_t)sizeof *r || !r->ok) return -1;
    *rss_kb = ru.ru_maxrss;
    return 0;
}

/* with_floor: fn polygonizes through polygonize(), whose floor pass then
 * runs in a second child. */
static void run_case(const char *name, case_fn fn, const void *arg, int with_floor)
{
    result r, f;
    long rss_kb, rss_floor;
    if (run_child(fn, arg, &r, &rss_kb)) {
        printf("%-30s failed\n", name);
        return;
    }
    /* The traversal floor in a child of its own: its arrays stay out of
     * the polygonization's peak RSS. */
    if (with_floor) {
        floor_pass = 1;
        if (run_child(fn, arg, &f, &rss_floor) == 0) r.t_bfs = f.t_bfs;
        floor_pass = 0;
    }
    print_row(name, &r, rss_kb);
    if (plot_n < 64) {
        plot_faces[plot_n] = r.tris;
        plot_secs[plot_n++] = r.t_cpu;
    }
}

typedef struct gen_arg {
    size_t n;
    int bumpy;
} gen_arg;

static int case_gen(const void *a, result *r)
{
    const gen_arg *g = a;
    fct_mesh *m = NULL;
    if (make_sphere(&m, g->n, g->bumpy)) return -1;
    int rc = polygonize(m, r);
    fct_mesh_free(m);
    return rc;
}

static int case_file(const void *a, result *r)
{
    fct_mesh *m = NULL;
    if (fct_mesh_read(&m, (const char *)a, FCT_FMT_AUTO)) return -1;
    int rc = polygonize(m, r);
    fct_mesh_free(m);
    return rc;
}

typedef struct f2f_arg {
    const char *in, *out;
} f2f_arg;

/* File to file: read binary PLY, half-edges, polygonize, bridge, write. */
static int case_f2f(const void *a, result *r)
{
    const f2f_arg *f = a;
    fct_mesh *m = NULL, *out = NULL;
    fct_halfedge *he = NULL;
    fct_polygonization *p = NULL;
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = eps_opt;
    memset(r, 0, sizeof *r);
    double t0 = fct_time_now();
    if (fct_mesh_read(&m, f->in, FCT_FMT_AUTO)) return -1;
    double t1 = fct_time_now();
    if (fct_halfedge_new(&he, m)) return -1;
    double c1 = cpu_now();
    if (fct_poly_new(&p, m, he, &o)) return -1;
    r->t_cpu = cpu_now() - c1;
    fct_poly_report rep;
    fct_poly_report_get(&rep, p);
    fct_mesh_write_opts wo = {FCT_FMT_PLY, 1, 0, 0};
    if (fct_poly_to_mesh(&out, p, FCT_POLYMESH_BRIDGE, 0) || fct_mesh_write(f->out, out, &wo))
        return -1;
    double t2 = fct_time_now();
    r->tris = m->n_triangles;
    r->polys = rep.n_polygons;
    r->t_he = t1 - t0; /* reported as "read" here */
    r->t_grow = rep.t_grow;
    r->t_boundary = rep.t_boundary;
    r->t_fit = rep.t_fit;
    r->t_place = rep.t_place;
    r->t_total = t2 - t0;
    r->ok = 1;
    fct_mesh_free(out);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return 0;
}

/* A flat plate with k x k square holes: at eps = 1 one polygon with k^2
 * holes, whose output needs every hole bridged (a plain bridging is
 * O(n h)).  Reported: polygonize, bridge (the n-gon
 * output) and triangulate times; target: linear in faces, like the rest. */
static void case_plate(int k)
{
    int g = 2 * k + 1;
    uint32_t nv = (uint32_t)((g + 1) * (g + 1)), nt = 2u * (uint32_t)(g * g - k * k), t = 0;
    double *pos = malloc(sizeof(double) * 3 * nv);
    uint32_t *tri = malloc(sizeof(uint32_t) * 3 * nt);
    if (!pos || !tri) {
        free(pos);
        free(tri);
        return;
    }
    for (int y = 0, v = 0; y <= g; y++)
        for (int x = 0; x <= g; x++, v++) pos[3 * v] = x, pos[3 * v + 1] = y, pos[3 * v + 2] = 0;
    for (int y = 0; y < g; y++)
        for (int x = 0; x < g; x++) {
            if ((x & 1) && (y & 1)) continue; /* a hole */
            uint32_t a = (uint32_t)(y * (g + 1) + x), b = a + 1, c = a + (uint32_t)g + 2,
                     d = a + (uint32_t)g + 1;
            const uint32_t q[6] = {a, b, c, a, c, d};
            memcpy(tri + 3 * (size_t)t, q, sizeof q);
            t += 2;
        }
    fct_mesh *m = NULL, *o1 = NULL, *o2 = NULL;
    fct_halfedge *he = NULL;
    fct_polygonization *p = NULL;
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = 1.0;
    if (fct_mesh_new_copy(&m, nv, pos, nt, NULL, tri, NULL) == 0 && fct_halfedge_new(&he, m) == 0) {
        double t0 = fct_time_now();
        int rc = fct_poly_new(&p, m, he, &o);
        double t1 = fct_time_now();
        rc = rc ? rc : fct_poly_to_mesh(&o1, p, FCT_POLYMESH_NGONS, 0);
        double t2 = fct_time_now();
        rc = rc ? rc : fct_poly_to_mesh(&o2, p, FCT_POLYMESH_TRIANGULATE, 0);
        double t3 = fct_time_now();
        if (!rc)
            printf("perforated plate %3dx%-3d %8u tris, %6d holes: polygonize %7.1f, bridge %7.1f, "
                   "triangulate %7.1f ms\n",
                   k, k, nt, k * k, 1e3 * (t1 - t0), 1e3 * (t2 - t1), 1e3 * (t3 - t2));
        else printf("perforated plate %dx%d failed: %s\n", k, k, fct_last_error());
    }
    fct_mesh_free(o1);
    fct_mesh_free(o2);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    free(pos);
    free(tri);
}

int main(int argc, char **argv)
{
    size_t sizes[8] = {100000, 1000000, 4000000};
    int n_sizes = 3;
    const char *data = getenv("FCT_SHARED_DATA");
    const char *tmp = "/tmp", *plot = NULL;
    if (!data || !*data) data = "../shared/data";
    /* As facetdb polygonize and sweep do: reuse freed memory (fewer page
     * faults from one repetition to the next); --fresh-memory turns it off. */
    int fresh = 0;
    for (int i = 1; i < argc; i++) fresh |= !strcmp(argv[i], "--fresh-memory");
    if (!fresh) {
        mallopt(M_MMAP_THRESHOLD, 1 << 30);
        mallopt(M_TRIM_THRESHOLD, 1 << 30);
    }
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--sizes") && i + 1 < argc) {
            n_sizes = 0;
            for (char *s = strtok(argv[++i], ","); s && n_sizes < 8; s = strtok(NULL, ","))
                sizes[n_sizes++] = (size_t)strtod(s, NULL);
        } else if (!strcmp(argv[i], "--eps") && i + 1 < argc) {
            eps_opt = strtod(argv[++i], NULL);
        } else if (!strcmp(argv[i], "--data") && i + 1 < argc) {
            data = argv[++i];
        } else if (!strcmp(argv[i], "--reps") && i + 1 < argc) {
            reps = atoi(argv[++i]);
            if (reps < 1) reps = 1;
        } else if (!strcmp(argv[i], "--tmp") && i + 1 < argc) {
            tmp = argv[++i];
        } else if (!strcmp(argv[i], "--plot") && i + 1 < argc) {
            plot = argv[++i];
        } else if (!strcmp(argv[i], "--fresh-memory")) { /* read above */
        } else {
            fprintf(stderr, "usage: bench_poly [--sizes N,N] [--eps E] [--data DIR] [--reps N] "
                            "[--tmp DIR] [--fresh-memory] [--plot OUT.svg]\n");
            return 2;
        }
    }
    printf(
        "eps %.3f, best of %d; times in ms (wall); ns/tri and Mtri/s for grow+boundary+fit+place;\n"
        "cpu ns: thread CPU time of the whole fct_poly_new per triangle\n",
        eps_opt, reps);
    printf("%-30s %9s %7s %7s %7s %6s %6s %6s %7s %7s %7s %7s\n", "mesh", "tris", "#P", "hedge",
           "grow", "bound", "fit", "place", "ns/tri", "cpu ns", "Mtri/s", "RSS B/t");
    for (int i = 0; i < n_sizes; i++)
        for (int b = 1; b >= 0; b--) {
            gen_arg g = {sizes[i], b};
            char name[64];
            snprintf(name, sizeof name, "%s sphere %zuk", b ? "bumpy" : "plain", sizes[i] / 1000);
            run_case(name, case_gen, &g, 1);
        }
    static const char *real[] = {"paper/bunny-34834v-69664f.off",
                                 "cgal/bunny00.off",
                                 "cgal/ChineseDragon-10kv.off",
                                 "cgal/camel.off",
                                 "cgal/fandisk.off",
                                 "cgal/elephant.off",
                                 "cgal/mech-holes-shark.off",
                                 "cgal/pig.stl"};
    for (size_t i = 0; i < sizeof real / sizeof real[0]; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", data, real[i]);
        if (access(path, R_OK)) continue;
        run_case(real[i], case_file, path, 1);
    }
    if (plot) {
        /* Fig. 5 of the paper: time against size for the cases above
         * (points sorted by size so the line runs left to right). */
        for (uint32_t a = 1; a < plot_n; a++)
            for (uint32_t b = a; b > 0 && plot_faces[b - 1] > plot_faces[b]; b--) {
                double tf = plot_faces[b], ts = plot_secs[b];
                plot_faces[b] = plot_faces[b - 1], plot_secs[b] = plot_secs[b - 1];
                plot_faces[b - 1] = tf, plot_secs[b - 1] = ts;
            }
        char title[64];
        snprintf(title, sizeof title, "Polygonization time, eps %.3f", eps_opt);
        FILE *fp = fopen(plot, "w");
        if (!fp || fct_plot_time_svg(fp, title, plot_n, plot_faces, plot_secs) != 0)
            fprintf(stderr, "bench_poly: cannot write %s: %s\n", plot,
                    fp ? fct_last_error() : "open failed");
        if (fp) fclose(fp);
    }
    printf("file to file (binary PLY in and out; 'hedge' column = read time):\n");
    for (int i = 0; i < n_sizes; i++) {
        if (sizes[i] < 1000000) continue;
        char in[4096], out[4096], name[64];
        snprintf(in, sizeof in, "%s/bench_poly_%zu.ply", tmp, sizes[i]);
        snprintf(out, sizeof out, "%s/bench_poly_%zu_out.ply", tmp, sizes[i]);
        /* The input is made in a child of its own: made here, its freed
         * pages would stay resident in this process (mallopt above) and
         * every case's child would pay copy-on-write faults on them. */
        fflush(stdout);
        pid_t pid = fork();
        if (pid == 0) {
            fct_mesh *m = NULL;
            fct_mesh_write_opts wo = {FCT_FMT_PLY, 1, 0, 0};
            int bad = make_sphere(&m, sizes[i], 1) || fct_mesh_write(in, m, &wo);
            if (bad) fprintf(stderr, "cannot write %s: %s\n", in, fct_last_error());
            _exit(bad);
        }
        int status = 0;
        if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status))
            continue;
        f2f_arg f = {in, out};
        snprintf(name, sizeof name, "bumpy sphere %zuk ply->ply", sizes[i] / 1000);
        run_case(name, case_f2f, &f, 0);
        remove(in);
        remove(out);
    }
    /* Holes: k x k on a plate, in the largest size's range (k = 200: 240k
     * triangles, 40000 holes). */
    for (int k = 50; k <= 200; k *= 2) case_plate(k);
    return 0;
}
