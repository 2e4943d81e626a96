/* libFuzzer target for one reader; FUZZ_FORMAT (FCT_FMT_OFF, ...) is set by
 * tests/fuzz/CMakeLists.txt, one executable per reader. */
#include "fuzz_body.h"

#include <stdlib.h>

#ifndef FUZZ_FORMAT
#define FUZZ_FORMAT FCT_FMT_AUTO
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (fct_fuzz_one(data, size, FUZZ_FORMAT)) abort();
    return 0;
}
