/* check_test_util.h - what the check and orientation tests share (tests/
 * only): a check run and small meshes with known defects. */
#ifndef CHECK_TEST_UTIL_H
#define CHECK_TEST_UTIL_H

#include "facet_engine.h"
#include "fct_test.h"

#define PI 3.14159265358979323846

static inline int run_check(const fct_mesh *m, fct_mesh_check_report *r)
{
    fct_halfedge *he = NULL;
    int rc = fct_halfedge_new(&he, m);
    if (rc == 0) rc = fct_mesh_check(r, m, he);
    fct_halfedge_free(he);
    return rc;
}

#endif
