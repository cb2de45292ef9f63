#include "lsa_options.h"

size_t cli_lsa_mode_rows(cli_opt *rows, cli_lsa_modes *m, int with_tol, const char *tol_json) {
  const cli_opt table[] = {
      {.name = "--nmax", .meta = "N", .kind = CLI_OPT_INT, .dest = &m->nmax, .min = 1, .max = 1e18,
       .help = "modes n = 1..N (2D: 0 <= n, m <= N); default N/2 of the grid"},
      {.name = "--kmax", .meta = "K", .kind = CLI_OPT_DOUBLE, .dest = &m->kmax, .min = CLI_TINY, .max = CLI_BIG,
       .help = "every mode with |k| <= K instead"},
      {.name = "--continuous", .meta = "NK", .kind = CLI_OPT_INT, .dest = &m->nk, .min = 2, .max = 1e18,
       .help = "a continuous grid k_i = i K / NK, i = 1..NK (infinite domain; K from --kmax)"},
      {.name = "--class-rule", .meta = "RULE", .kind = CLI_OPT_STRING, .dest = &m->rule_name,
       .help = "leading (default): the class of the leading eigenvalue; any-oscillatory:\n"
               "oscillatory when any growing mode is complex"},
      {.name = "--tol", .meta = "TOL", .kind = CLI_OPT_DOUBLE, .dest = &m->tol, .min = CLI_TINY, .max = CLI_BIG,
       .json = tol_json, .help = "tolerance of the boundaries (default 1e-8)"},
  };
  size_t n = with_tol ? 5 : 4;
  for (size_t k = 0; k < n; k++) rows[k] = table[k];
  return n;
}
