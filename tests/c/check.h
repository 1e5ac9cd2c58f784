/* The C hosts' check: counts a failure and says where, without stopping (the host exits non-zero
 * at the end when `failures` is not 0). */
#ifndef TANKER_TESTS_CHECK_H
#define TANKER_TESTS_CHECK_H

#include <stdio.h>

static int failures = 0;
#define CHECK(cond, ...)                                         \
    do {                                                         \
        if (!(cond)) {                                           \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                        \
            fprintf(stderr, "\n");                               \
            failures++;                                          \
        }                                                        \
    } while (0)

#endif
