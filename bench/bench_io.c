/* bench_io: read speed and peak memory of every mesh format.
 *
 *   bench_io [quick] [DIR]
 *
 * Generates UV spheres of about 1M and 4M triangles (quick: 100k), writes
 * each in every format to DIR (default $TMPDIR or /tmp), then reads every
 * file in a fresh child process (so peak RSS is that read's alone) and
 * reports MB/s (wall clock and CPU time: on a shared machine the CPU figure
 * is the steadier one), the half-edge build time and the peak RSS per
 * triangle of the read, then of the half-edge build on top ("r+he").  ASCII
 * STL is skipped at 4M triangles (1.2 GB).  Not a test: numbers go to
 * stdout. */
#include "facet_engine.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Peak resident set of this process in kB (VmHWM: unlike getrusage's
 * ru_maxrss it starts afresh at exec, so the parent's mesh does not count). */
static long peak_kb(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (fp && fgets(line, sizeof line, fp))
        if (!strncmp(line, "VmHWM:", 6)) kb = atol(line + 6);
    if (fp) fclose(fp);
    if (kb < 0) {
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        kb = ru.ru_maxrss;
    }
    return kb;
}

/* Child: read one file, build the half-edges, print one line of numbers. */
static int child_read(const char *path)
{
    long base = peak_kb();
    double t0 = fct_time_now(), c0 = cpu_now();
    fct_mesh *m = NULL;
    if (fct_mesh_read(&m, path, FCT_FMT_AUTO)) {
        fprintf(stderr, "bench_io: %s\n", fct_last_error());
        return 1;
    }
    double t1 = fct_time_now(), c1 = cpu_now();
    long after_read = peak_kb();
    fct_halfedge *he = NULL;
    double t2 = fct_time_now();
    int rc = fct_halfedge_new(&he, m);
    double t3 = fct_time_now();
    long after_he = peak_kb();
    printf("%.6f %.6f %ld %ld %ld %u %u %.6f\n", t1 - t0, rc ? -1.0 : t3 - t2, base, after_read,
           after_he, m->n_triangles, m->n_vertices, c1 - c0);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return 0;
}

static int run_child(const char *self, const char *path, double *t_read, double *t_he,
                     double *b_read, double *b_total, uint32_t *n_tri, double *c_read)
{
    int fds[2];
    if (pipe(fds)) return -1;
    pid_t pid = fork();
    if (pid == 0) {
        dup2(fds[1], 1);
        close(fds[0]);
        execl(self, self, "--child", path, (char *)NULL);
        _exit(127);
    }
    close(fds[1]);
    FILE *fp = fdopen(fds[0], "r");
    long base = 0, ar = 0, ah = 0;
    unsigned nt = 0, nv = 0;
    int got = fp ? fscanf(fp, "%lf %lf %ld %ld %ld %u %u %lf", t_read, t_he, &base, &ar, &ah, &nt,
                          &nv, c_read)
                 : 0;
    if (fp) fclose(fp);
    int st = 0;
    waitpid(pid, &st, 0);
    if (got != 8 || !WIFEXITED(st) || WEXITSTATUS(st)) return -1;
    *b_read = (double)(ar - base) * 1024.0 / nt;
    *b_total = (double)(ah - base) * 1024.0 / nt;
    *n_tri = nt;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "--child")) return child_read(argv[2]);
    int quick = argc > 1 && !strcmp(argv[1], "quick");
    const char *dir = argc > 1 + quick ? argv[1 + quick] : getenv("TMPDIR");
    if (!dir) dir = "/tmp";
    char self[4096];
    ssize_t sl = readlink("/proc/self/exe", self, sizeof self - 1);
    if (sl <= 0) return 1;
    self[sl] = '\0';
    struct {
        const char *ext, *label;
        fct_mesh_write_opts o;
    } fmts[] = {{"off", "OFF ascii", {FCT_FMT_OFF, 0, 0, 0}},
                {"obj", "OBJ ascii", {FCT_FMT_OBJ, 0, 0, 0}},
                {"ply", "PLY ascii", {FCT_FMT_PLY, 0, 0, 0}},
                {"le.ply", "PLY binary LE", {FCT_FMT_PLY, 1, 0, 0}},
                {"be.ply", "PLY binary BE", {FCT_FMT_PLY, 1, 1, 0}},
                {"stl", "STL binary", {FCT_FMT_STL, 1, 0, 0}},
                {"a.stl", "STL ascii", {FCT_FMT_STL, 0, 0, 0}}};
    /* stacks x slices: 2 slices (stacks - 1) triangles */
    uint32_t sizes[2][2] = {{500, 1000}, {1000, 2000}};
    int n_sizes = quick ? 1 : 2;
    if (quick) sizes[0][0] = 160, sizes[0][1] = 320;
    printf("%-14s %10s %8s %8s %7s %8s %7s %9s %11s\n", "format", "triangles", "MB", "read s",
           "MB/s", "cpu s", "MB/cpu", "he ns/tri", "B/tri r+he");
    for (int s = 0; s < n_sizes; s++) {
        fct_mesh *m = NULL;
        if (fct_gen_sphere(&m, 1.0, sizes[s][0], sizes[s][1])) {
            fprintf(stderr, "bench_io: %s\n", fct_last_error());
            return 1;
        }
        for (size_t f = 0; f < sizeof fmts / sizeof fmts[0]; f++) {
            if (s == 1 && fmts[f].o.format == FCT_FMT_STL && !fmts[f].o.binary)
                continue; /* 1.2 GB */
            char path[4200];
            snprintf(path, sizeof path, "%s/bench_io_%u.%s", dir, m->n_triangles, fmts[f].ext);
            if (fct_mesh_write(path, m, &fmts[f].o)) {
                fprintf(stderr, "bench_io: %s\n", fct_last_error());
                continue;
            }
            struct stat st;
            stat(path, &st);
            double mb = (double)st.st_size / 1e6, tr = 0, th = 0, br = 0, bt = 0, cr = 0;
            uint32_t nt = 0;
            /* best of two reads: the first also warms the page cache */
            double best = 1e30, best_cpu = 1e30, best_he = 1e30;
            for (int rep = 0; rep < 2; rep++) {
                if (run_child(self, path, &tr, &th, &br, &bt, &nt, &cr)) {
                    fprintf(stderr, "bench_io: reading %s failed\n", path);
                    break;
                }
                if (tr < best) best = tr;
                if (cr < best_cpu) best_cpu = cr;
                if (th < best_he) best_he = th;
            }
            printf("%-14s %10u %8.1f %8.3f %7.0f %8.3f %7.0f %9.1f %6.0f+%-4.0f\n", fmts[f].label,
                   nt, mb, best, mb / best, best_cpu, mb / best_cpu, best_he * 1e9 / (nt ? nt : 1),
                   br, bt - br);
            fflush(stdout);
            unlink(path);
        }
        fct_mesh_free(m);
    }
    return 0;
}
