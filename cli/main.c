/* facetdb: the command table and dispatch, in git's manner. */
#define _DEFAULT_SOURCE /* sbrk, madvise */
#include "cli.h"
#include "facet_engine.h"

#include <errno.h>
#include <malloc.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

typedef struct cli_command {
    const char *name;
    int (*fn)(int, char **);
    const char *summary;
    const char *usage;
} cli_command;

#define CLI_ENTRY(name, summary) {#name, cmd_##name, summary, cmd_##name##_usage},
static const cli_command commands[] = {CLI_COMMANDS(CLI_ENTRY)};
#undef CLI_ENTRY
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static const cli_command *find_command(const char *name)
{
    for (size_t i = 0; i < N_COMMANDS; i++)
        if (!strcmp(commands[i].name, name)) return &commands[i];
    return NULL;
}

int cli_print_usage(FILE *fp, const char *cmd)
{
    const cli_command *c = find_command(cmd);
    if (!c) return CLI_USAGE;
    fputs(c->usage, fp);
    /* Every command keeps git's convention; those with more to say about
     * it (check, polygonize, sweep, render) say it in their own text. */
    if (!strstr(c->usage, "Exit status"))
        fputs("\nExit status: 0 ok, 1 failure, 2 usage error.\n", fp);
    return 0;
}

static const char version_usage[] = "usage: facetdb version\n       facetdb --version\n\n"
                                    "Print the version of facetdb.\n";

static void print_overview(FILE *fp)
{
    fprintf(fp, "usage: facetdb [--version] [--help] <command> [<args>]\n\n"
                "facetdb turns triangle meshes into planar polygons and finds similar shapes.\n\n"
                "commands:\n");
    for (size_t i = 0; i < N_COMMANDS; i++)
        fprintf(fp, "   %-11s %s\n", commands[i].name, commands[i].summary);
    fprintf(fp, "\n'facetdb help <command>' describes one command.\n");
}

static int cmd_help(int argc, char **argv)
{
    if (argc < 2) {
        print_overview(stdout);
        return CLI_OK;
    }
    if (!strcmp(argv[1], "version")) {
        fputs(version_usage, stdout);
        return CLI_OK;
    }
    if (!strcmp(argv[1], "help")) {
        fputs("usage: facetdb help [COMMAND]\n\nWithout COMMAND, list the commands; with one, "
              "describe it (as 'facetdb COMMAND --help').\n",
              stdout);
        return CLI_OK;
    }
    if (cli_print_usage(stdout, argv[1]) != 0)
        return cli_usage_error("help", "'%s' is not a facetdb command", argv[1]);
    return CLI_OK;
}

/* Back the heap with transparent huge pages.  A first touch of a 4 KiB page
 * can cost more than the work done on it, so the engine's arrays under
 * 2 MiB (which stay on small pages: see util/alloc.c) would spend longer
 * faulting than computing on small and medium meshes.  glibc does this itself with
 * GLIBC_TUNABLES=glibc.malloc.hugetlb=1, which can only be set before the
 * process starts; so the heap is grown once by HEAP_RESERVE (address space
 * only: pages are backed when touched, 2 MiB at a time) and advised.  Growth
 * beyond it gets small pages again, except the engine's big arrays, which
 * advise themselves.  A hint: any failure leaves the heap as it was. */
#define HEAP_RESERVE ((size_t)96 << 20)
static void heap_on_huge_pages(void)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)2 << 20;
    mallopt(M_TOP_PAD, (int)HEAP_RESERVE);
    void *p = malloc((size_t)4 << 20); /* beyond the start-up heap: it grows */
    if (!p) return;
    void *end = sbrk(0);
    uintptr_t lo = ((uintptr_t)p + huge - 1) & ~(huge - 1), hi = (uintptr_t)end & ~(huge - 1);
    if (end != (void *)-1 && hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
    free(p);
    mallopt(M_TOP_PAD, 128 << 10); /* glibc's default again */
#endif
}

/* Output that could not be written is a failure: a command that printed
 * its report into a full disk or a closed pipe must not exit 0. */
static int stdout_checked(int rc)
{
    errno = 0;
    if ((fflush(stdout) == 0 && !ferror(stdout)) || rc != CLI_OK) return rc; /* failed: said why */
    fprintf(stderr, "facetdb: cannot write standard output: %s\n", strerror(errno ? errno : EIO));
    return CLI_FAIL;
}

static int run(int argc, char **argv);

int main(int argc, char **argv) { return stdout_checked(run(argc, argv)); }

static int run(int argc, char **argv)
{
    /* Every command polygonizes: keep freed memory in the heap for the next
     * allocation instead of returning it to the kernel, since page faults are
     * a large share of the polygonization's time on small and medium meshes
     * and index/query/eval process model after model (docs/polygonization.md). */
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    heap_on_huge_pages();
    if (argc < 2) {
        print_overview(stderr);
        return CLI_USAGE;
    }
    const char *name = argv[1];
    if (!strcmp(name, "--version") || !strcmp(name, "version")) {
        if (argc > 2) {
            fprintf(stderr, "facetdb version: too many arguments\n%s", version_usage);
            return CLI_USAGE;
        }
        printf("facetdb version %s\n", FCT_VERSION_STRING);
        return CLI_OK;
    }
    if (!strcmp(name, "--help") || !strcmp(name, "-h") || !strcmp(name, "help"))
        return cmd_help(argc - 1, argv + 1);
    const cli_command *c = find_command(name);
    if (!c) {
        fprintf(stderr, "facetdb: '%s' is not a facetdb command; see 'facetdb help'\n", name);
        return CLI_USAGE;
    }
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--")) break;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(c->usage, stdout);
            return CLI_OK;
        }
    }
    /* Commands parse with opterr 0 and word their own option errors
     * (cli_option_error); argv[0] is still the command, for anything that
     * prints it. */
    static char prog[64];
    snprintf(prog, sizeof prog, "facetdb %s", name);
    argv[1] = prog;
    return c->fn(argc - 1, argv + 1);
}
