/* facetdb check: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_check_usage[] = "usage: facetdb check (not built yet)\n";

int cmd_check(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'check' is not built yet");
}
