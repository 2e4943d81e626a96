/* Checked array allocation on transparent huge pages (fct_malloc_array and
 * friends). */
#include "facet_util.h"

#include <malloc.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

/* Page faults are the largest single cost of a big mesh on a fresh process:
 * a 4 KiB page faults once per 4 KiB touched, a 2 MiB transparent huge page
 * once per 2 MiB, at a small multiple of the cost.  So every array of at
 * least HUGE_MIN bytes is advised as huge before it is touched
 * (docs/architecture.md, "Memory").  The threshold trades the rounding
 * (under one huge page per array) against faults: lower, small runs waste
 * memory on rounding; higher, big runs fault on small pages.
 *
 * The blocks are plain malloc blocks, not posix_memalign ones: glibc's
 * memalign asks for size + alignment every time, so in a heap that keeps
 * freed memory (facetdb raises the mmap threshold) a freed aligned block
 * could never take the next one and the heap would grow with every
 * polygonization.  The size asked is k huge pages less 24 bytes,
 * so where malloc maps a block on its own (above its mmap threshold, the
 * default for big blocks) the mapping is exactly k huge pages, which Linux
 * (6.7 on) puts on a 2 MiB boundary: the block starts 16 bytes past one.
 * The advice covers every huge page the block fills but for at most 64
 * bytes of malloc's own header; the first of them was touched by that
 * header before any advice, as a small page, so it is collapsed into a huge
 * one at once (MADV_COLLAPSE, Linux 6.1), or its faults would be small ones.
 * Either call failing costs only speed.
 * free() releases the blocks. */
#define HUGE_PAGE ((size_t)2 << 20)
#define HUGE_MIN ((size_t)2 << 20)
#define MALLOC_HEAD 24 /* glibc maps a request of k huge pages less this as k huge pages */
#define HEAD_SLACK 64  /* at most this much of malloc's own bytes share the block's pages */

#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(MADV_COLLAPSE)
#define MADV_COLLAPSE 25
#endif

static void *huge_alloc(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    size_t r = ((bytes + MALLOC_HEAD + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1)) - MALLOC_HEAD;
    if (r < bytes) return NULL;
    void *p = malloc(r);
    if (!p) return NULL;
    uintptr_t a = (uintptr_t)p, b = a + r;
    const uintptr_t mask = ~(uintptr_t)(HUGE_PAGE - 1);
    uintptr_t lo = a & mask, hi = (b + HUGE_PAGE - 1) & mask;
    int head = a - lo <= HEAD_SLACK; /* the huge page holding malloc's header */
    if (!head) lo += HUGE_PAGE;
    if (hi - b > HEAD_SLACK) hi -= HUGE_PAGE;
    if (hi > lo) {
        (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE); /* hints: failure is harmless */
        if (head) (void)madvise((void *)lo, HUGE_PAGE, MADV_COLLAPSE);
    }
    return p;
#else
    return malloc(bytes);
#endif
}

static int mul_ok(size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size) {
        fct_error_set(FCT_ERR_NOMEM, "allocation of %zu x %zu bytes overflows", n, size);
        return 0;
    }
    return 1;
}

void *fct_malloc_array(size_t n, size_t size)
{
    if (!mul_ok(n, size)) return NULL;
    size_t bytes = n && size ? n * size : 1;
    void *p = bytes >= HUGE_MIN ? huge_alloc(bytes) : malloc(bytes);
    if (!p) fct_error_set(FCT_ERR_NOMEM, "out of memory allocating %zu bytes", bytes);
    return p;
}

void *fct_realloc_array(void *old, size_t n, size_t size)
{
    if (!mul_ok(n, size)) return NULL;
    size_t bytes = n && size ? n * size : 1;
    void *p;
    if (bytes < HUGE_MIN) {
        p = realloc(old, bytes);
    } else {
        /* Growing into a big block: a fresh advised block and one copy,
         * rather than realloc's move into pages that would fault as small
         * ones before any advice could reach them. */
        size_t have = old ? malloc_usable_size(old) : 0;
        if (old && have >= bytes) return old;
        p = huge_alloc(bytes);
        if (p && old) {
            memcpy(p, old, have < bytes ? have : bytes);
            free(old);
        }
    }
    if (!p) fct_error_set(FCT_ERR_NOMEM, "out of memory allocating %zu bytes", bytes);
    return p;
}

void *fct_calloc_array(size_t n, size_t size)
{
    if (!mul_ok(n, size)) return NULL;
    size_t bytes = n && size ? n * size : 1;
    void *p;
    if (bytes >= HUGE_MIN) {
        p = huge_alloc(bytes);
        if (p) memset(p, 0, bytes);
    } else {
        p = calloc(1, bytes);
    }
    if (!p) fct_error_set(FCT_ERR_NOMEM, "out of memory allocating %zu bytes", bytes);
    return p;
}
