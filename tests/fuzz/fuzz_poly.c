/* libFuzzer target for the whole path: read (any format) -> half-edges ->
 * check / orient -> polygonize (two thresholds, two option sets) -> report
 * -> output meshes.  The body is in fuzz_poly_body.h, shared with
 * tests/test_engine_io_corpus.c.  Inputs over 64 kB are skipped. */
#include "fuzz_poly_body.h"

#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (fct_fuzz_poly_one(data, size)) {
        fprintf(stderr, "fuzz_poly: %s (last error: %s)\n", fct_fuzz_poly_why, fct_last_error());
        abort();
    }
    return 0;
}
