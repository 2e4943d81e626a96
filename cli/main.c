/* facetdb: the command table and dispatch, in git's manner. */
#include "cli.h"
#include "facet_engine.h"

#include <malloc.h>
#include <string.h>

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
    return 0;
}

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
    if (cli_print_usage(stdout, argv[1]) != 0)
        return cli_usage_error("help", "'%s' is not a facetdb command", argv[1]);
    return CLI_OK;
}

int main(int argc, char **argv)
{
    /* Every command polygonizes: keep freed memory in the heap for the next
     * allocation instead of returning it to the kernel, since page faults are
     * a large share of the polygonization's time on small and medium meshes
     * and index/query/eval process model after model (docs/polygonization.md). */
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    if (argc < 2) {
        print_overview(stderr);
        return CLI_USAGE;
    }
    const char *name = argv[1];
    if (!strcmp(name, "--version") || !strcmp(name, "version")) {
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
    return c->fn(argc - 1, argv + 1);
}
