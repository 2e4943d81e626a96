/* facetdb synth: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_synth_usage[] = "usage: facetdb synth (not built yet)\n";

int cmd_synth(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'synth' is not built yet");
}
