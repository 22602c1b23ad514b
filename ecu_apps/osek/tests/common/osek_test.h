/* Helpers of the OSEK test firmware (tests/osek/test_osek_firmware.cpp): an event log compared at the end and
 * checks that print "WRONG …" and count failures. The firmware ends with ShutdownOS(E_OK) when all passed. */
#ifndef OSEK_TEST_H
#define OSEK_TEST_H

#include <stdio.h>
#include <string.h>

#include "bsp/bsp.h"
#include "os.h"

static char test_log[512];
static unsigned test_log_len;
static unsigned test_failures;

/* Appends `what` and a space to the log. */
static inline void log_event(const char* what)
{
    SuspendAllInterrupts();
    const size_t n = strlen(what);
    if (test_log_len + n + 1 < sizeof test_log) {
        memcpy(test_log + test_log_len, what, n);
        test_log_len += (unsigned)n;
        test_log[test_log_len++] = ' ';
        test_log[test_log_len] = 0;
    }
    ResumeAllInterrupts();
}

#define CHECK(cond)                                                                                                 \
    do {                                                                                                            \
        if (!(cond)) {                                                                                              \
            printf("WRONG %s:%d: %s\n", __FILE__, __LINE__, #cond);                                                 \
            ++test_failures;                                                                                        \
        }                                                                                                           \
    } while (0)

/* Compares the log with `expected`, prints "<name>: log <log>" and "<name>: passed" or the difference, then shuts
 * the OS down with E_OK (exit code 0) or 1. */
static inline void finish(const char* name, const char* expected)
{
    printf("%s: log %s\n", name, test_log);
    if (strcmp(test_log, expected) != 0) {
        printf("WRONG log, expected %s\n", expected);
        ++test_failures;
    }
    if (test_failures == 0) printf("%s: passed\n", name);
    ShutdownOS(test_failures ? 1 : E_OK);
}

#endif
