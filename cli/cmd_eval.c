/* facetdb eval: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_eval_usage[] = "usage: facetdb eval (not built yet)\n";

int cmd_eval(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'eval' is not built yet");
}
