#include "afsim/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <time.h>

afsim_status afsim_error_set(afsim_error *err, afsim_status st, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = st;
  }
  return st;
}

void afsim_error_clear(afsim_error *err) {
  if (err) {
    err->status = AFSIM_OK;
    err->msg[0] = '\0';
  }
}

int afsim_exit_code(afsim_status st) {
  switch (st) {
    case AFSIM_OK: return 0;
    case AFSIM_ERR_INPUT: return 2;
    case AFSIM_INTERRUPTED: return 130;
    case AFSIM_ERR_IO: /* a write failed (full disk, I/O error): the run failed, the input was fine */
    case AFSIM_ERR_RUN:
    case AFSIM_ERR_NOMEM:
    default: return 1;
  }
}

const char *afsim_version(void) { return AFSIM_VERSION_STRING; }

double afsim_wall_time(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
