/* bench_halfedge: half-edge build, check and orient on 1M and 4M triangles.
 *
 *     bench_halfedge [--quick] [--read DIR]
 *
 * For a torus (valence 6 everywhere), a UV sphere (two poles of valence =
 * slices, the sorting path) and a shuffled torus (vertices and faces in
 * random order: the worst case for caches), prints the first ("cold": fresh
 * pages) and best of the next two ("warm") build times in ns per triangle,
 * wall and CPU, the CPU time of the check and of orient, and the peak
 * resident memory per triangle while the mesh and its half-edges are built
 * and while the mesh is checked (Linux: VmHWM reset through
 * /proc/self/clear_refs once the mesh exists, so the generator's own
 * temporaries are not counted).  With --read DIR it also writes the 1M
 * torus as OFF into DIR and measures the peak of read + half-edge build in
 * that same way.  --quick runs the 1M meshes only.
 */
#include "facet_engine.h"

#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Peak resident set (VmHWM) in bytes, 0 when unknown. */
static double peak_rss(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    char line[256];
    double kb = 0;
    if (!fp) return 0;
    while (fgets(line, sizeof line, fp))
        if (!strncmp(line, "VmHWM:", 6)) kb = atof(line + 6);
    fclose(fp);
    return kb * 1024.0;
}

/* Reset the peak to the current resident size (Linux >= 4.0). */
static int reset_peak(void)
{
    FILE *fp = fopen("/proc/self/clear_refs", "w");
    if (!fp) return -1;
    int ok = fputs("5", fp) >= 0;
    return fclose(fp) == 0 && ok ? 0 : -1;
}

/* CPU time of this process in seconds: the machine is shared, and wall
 * time then measures the neighbours as much as the code. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_mesh(const char *name, fct_mesh *m)
{
    const double nt = m->n_triangles;
    double cold = 0, cold_cpu = 0, warm = 1e30, warm_cpu = 1e30;
    int have_peak = reset_peak() == 0;
    double peak_build = 0, peak_check = 0;
    for (int rep = 0; rep < 3; rep++) {
        fct_halfedge *he = NULL;
        double c0 = cpu_now(), t0 = fct_time_now();
        if (fct_halfedge_new(&he, m)) {
            fprintf(stderr, "bench_halfedge: %s\n", fct_last_error());
            return 1;
        }
        double t = fct_time_now() - t0, c = cpu_now() - c0;
        if (rep == 0) {
            cold = t, cold_cpu = c;
            peak_build = have_peak ? peak_rss() : 0;
        } else {
            if (t < warm) warm = t;
            if (c < warm_cpu) warm_cpu = c;
        }
        fct_halfedge_free(he);
    }
    fct_halfedge *he = NULL;
    fct_mesh_check_report r;
    if (fct_halfedge_new(&he, m)) return 1;
    have_peak = have_peak && reset_peak() == 0;
    double c0 = cpu_now();
    if (fct_mesh_check(&r, m, he)) return 1;
    double t_check = cpu_now() - c0;
    peak_check = have_peak ? peak_rss() : 0;
    fct_halfedge_free(he);
    if (!r.closed || r.border_edges) {
        fprintf(stderr, "bench_halfedge: %s: unexpected report\n", name);
        return 1;
    }
    uint32_t flipped = 0;
    c0 = cpu_now();
    if (fct_mesh_orient(&flipped, m)) return 1;
    double t_orient = cpu_now() - c0;
    printf("%-12s %8.0f tris  build cold %6.1f (cpu %6.1f)  warm %6.1f (cpu %6.1f) ns/tri  "
           "check cpu %6.1f  orient cpu %6.1f ns/tri  peak build %5.1f  check %5.1f B/tri\n",
           name, nt, 1e9 * cold / nt, 1e9 * cold_cpu / nt, 1e9 * warm / nt, 1e9 * warm_cpu / nt,
           1e9 * t_check / nt, 1e9 * t_orient / nt, have_peak ? peak_build / nt : -1.0,
           have_peak ? peak_check / nt : -1.0);
    return 0;
}

static int write_off(const fct_mesh *m, const char *path)
{
    FILE *fp = fopen(path, "w");
    if (!fp) return -1;
    fprintf(fp, "OFF\n%u %u 0\n", m->n_vertices, m->n_triangles);
    for (uint32_t v = 0; v < m->n_vertices; v++)
        fprintf(fp, "%.9g %.9g %.9g\n", m->positions[3 * v], m->positions[3 * v + 1],
                m->positions[3 * v + 2]);
    for (uint32_t t = 0; t < m->n_triangles; t++)
        fprintf(fp, "3 %u %u %u\n", m->triangles[3 * t], m->triangles[3 * t + 1],
                m->triangles[3 * t + 2]);
    return fclose(fp);
}

/* One mesh case in a forked child: generated there (shuffled when asked),
 * the generator's freed temporaries handed back (malloc_trim) and the peak
 * reset, so "peak" is what the mesh and the build themselves hold, and no
 * case inherits the previous one's heap. */
static int run_case(int big, int kind)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) return 1;
    if (pid == 0) {
        uint32_t k = big ? 2 : 1; /* 1M: 1000 x 500 torus; 4M: 2000 x 1000 */
        fct_mesh *m = NULL;
        char name[64];
        static const char *names[] = {"torus", "shuffled", "sphere"};
        int rc = kind == 2 ? fct_gen_sphere(&m, 1, 500 * k + 1, 1000 * k)
                           : fct_gen_torus(&m, 3, 1, 1000 * k, 500 * k);
        if (!rc && kind == 1) rc = fct_mesh_shuffle(m, 1);
        if (rc) {
            fprintf(stderr, "bench_halfedge: %s\n", fct_last_error());
            _exit(1);
        }
        malloc_trim(0);
        snprintf(name, sizeof name, "%s %uM", names[kind], 1u * k * k);
        rc = bench_mesh(name, m);
        fflush(stdout);
        _exit(rc ? 1 : 0);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return 1;
    return !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

int main(int argc, char **argv)
{
    int quick = 0;
    const char *readdir = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--read") && i + 1 < argc) readdir = argv[++i];
        else {
            fprintf(stderr, "usage: bench_halfedge [--quick] [--read DIR]\n");
            return 2;
        }
    }
    int rc = 0;
    for (int big = 0; big <= (quick ? 0 : 1) && !rc; big++)
        for (int kind = 0; kind < 3 && !rc; kind++) rc |= run_case(big, kind);
    if (readdir && !rc) {
        fct_mesh *m = NULL;
        char path[4096];
        snprintf(path, sizeof path, "%s/bench_halfedge_1M.off", readdir);
        if (fct_gen_torus(&m, 3, 1, 1000, 500) || fct_mesh_shuffle(m, 2)) goto fail;
        if (write_off(m, path)) {
            fprintf(stderr, "bench_halfedge: cannot write '%s'\n", path);
            return 1;
        }
        double nt = m->n_triangles;
        fct_mesh_free(m);
        m = NULL;
        fct_halfedge *he = NULL;
        int have_peak = reset_peak() == 0;
        double base = peak_rss();
        double t0 = fct_time_now();
        if (fct_mesh_read(&m, path, FCT_FMT_AUTO)) goto fail;
        double t1 = fct_time_now();
        if (fct_halfedge_new(&he, m)) goto fail;
        double t2 = fct_time_now();
        double peak = peak_rss();
        printf("read+build 1M    read %.0f ms, build %.1f ns/tri, peak above baseline %.1f "
               "B/tri (baseline %.1f MB)\n",
               1e3 * (t1 - t0), 1e9 * (t2 - t1) / nt, have_peak ? (peak - base) / nt : -1.0,
               base / 1e6);
        fct_halfedge_free(he);
        fct_mesh_free(m);
        remove(path);
    }
    return rc;
fail:
    fprintf(stderr, "bench_halfedge: %s\n", fct_last_error());
    return 1;
}
