/* Options shared by afsim lsa, boundary and phase: which modes, which class rule, and the
 * tolerance of boundaries. */
#ifndef AFSIM_APP_LSA_OPTIONS_H
#define AFSIM_APP_LSA_OPTIONS_H

#include "cli.h"

typedef struct cli_lsa_modes {
  int nmax;              /* --nmax N (0: every mode of the grid) */
  double kmax;           /* --kmax K (0: none) */
  int nk;                /* --continuous NK (0: discrete modes) */
  const char *rule_name; /* --class-rule (NULL: leading) */
  double tol;            /* --tol (boundary, phase) */
} cli_lsa_modes;

#define CLI_LSA_MODE_ROWS 5

/* The rows of --nmax, --kmax, --continuous, --class-rule and (with_tol) --tol, echoed in
 * JSON as tol_json when not NULL, into rows (CLI_LSA_MODE_ROWS at most); their count. */
size_t cli_lsa_mode_rows(cli_opt *rows, cli_lsa_modes *m, int with_tol, const char *tol_json);

#endif
