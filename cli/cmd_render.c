/* facetdb render: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_render_usage[] = "usage: facetdb render (not built yet)\n";

int cmd_render(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'render' is not built yet");
}
