/* afsim: the command-line tool. Dispatches to one subcommand per file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "afsim/config.h"
#include "afsim/stepper.h"
#include "cli.h"
#include "commands.h"

/* The one list of subcommands (add a line here and a file app/cmd_NAME.c). */
static const cli_command commands[] = {
    {"run", "run one simulation from an INI file and --set overrides", cmd_run},
    {"sweep", "parameter sweeps on threads and MPI, resumable, with tables and figures", cmd_sweep},
    {"lsa", "linear stability: dispersion relation, class and analytic thresholds of one point", cmd_lsa},
    {"boundary", "phase boundaries by root-finding, continued along a second parameter with fits", cmd_boundary},
    {"phase", "phase diagram of the linear stability analysis over two parameters", cmd_phase},
    {"galerkin", "reduced M-mode Galerkin models (Appendix A), checked against the full PDE", cmd_galerkin},
    {"analyze", "pattern diagnostics of a run: PSD, incoherence, peaks, SVD, classification", cmd_analyze},
    {"bifurcation", "bifurcation diagram: extrema at a site against a parameter, Hopf onset", cmd_bifurcation},
    {"plot", "redraw a figure from a run file: kymograph, snapshot, section, timeseries, attractor, psd", cmd_plot},
    {"movie", "animation of a field of a run file (MP4 or GIF, with ffmpeg)", cmd_movie},
    {"paper", "the whole paper regenerated and judged claim by claim: figures, index.html, claims.json", cmd_paper},
};

/* OpenBLAS (Debian's pthread build) starts its worker threads while it is loaded, before
 * main; under a memory limit (ulimit -v) a worker spins for ever in blas_memory_alloc and
 * the process hangs at exit. So a process with an address-space limit and no
 * OPENBLAS_NUM_THREADS runs itself again with OPENBLAS_NUM_THREADS=1 (read by the library
 * as it loads; afsim's BLAS work, the SVDs of analyses, runs on one thread anyway). */
static void one_blas_thread_if_limited(char **argv) {
  struct rlimit rl;
  if (getenv("OPENBLAS_NUM_THREADS") || getrlimit(RLIMIT_AS, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return;
  if (setenv("OPENBLAS_NUM_THREADS", "1", 1) == 0) execv("/proc/self/exe", argv); /* returns only on failure */
}

static void usage(FILE *f) {
  fprintf(f,
          "afsim %s - pattern formation in active fluids regulated by chemical species\n"
          "(Das, Chaudhuri, Sinha, \"From Order to Chimeras\")\n\n"
          "usage: afsim COMMAND [CONFIG.ini] [--set SECTION.KEY=VALUE]... [options]\n"
          "       afsim COMMAND --help | afsim help COMMAND | afsim --version | afsim --build-info\n"
          "conventions of every command (docs/cli.md): --jobs N, --transient T0, --quiet, --json;\n"
          "data (tables, JSON) on stdout, messages and summaries on stderr\n\ncommands:\n",
          afsim_version());
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].summary);
  fprintf(f, "\ntime schemes (time.scheme):\n");
  for (int i = 0; i < afsim_stepper_count(); i++) {
    const afsim_stepper_type *s = afsim_stepper_at(i);
    fprintf(f, "  %-12s %s\n", s->name, s->summary);
  }
  char *keys = afsim_config_help_text();
  fprintf(f, "\nconfiguration keys (INI sections; --set SECTION.KEY=VALUE, or KEY=VALUE when unique):\n%s",
          keys ? keys : "");
  free(keys);
  fprintf(f, "\nexit codes: 0 success, 1 run failed (e.g. blow-up), 2 bad input, 130/143 interrupted\n");
}

/* afsim --build-info: the version line of --version, then one "name: value" line per build
 * option (docs/cli.md); the tests read "mpi:" to skip what needs MPI (tests/clitest.sh). */
static void build_info(void) {
#ifdef AFSIM_HAVE_MPI /* -DAFSIM_MPI=OFF leaves it undefined: cmake/mpi.cmake */
  const char *mpi = "yes";
#else
  const char *mpi = "no";
#endif
  printf("afsim %s\nmpi: %s\n", afsim_version(), mpi);
}

int main(int argc, char **argv) {
  one_blas_thread_if_limited(argv);
  if (argc < 2) {
    usage(stderr);
    return CLI_BAD_INPUT;
  }
  if (strcmp(argv[1], "help") == 0 && argc > 2) {
    /* afsim help CMD is afsim CMD --help */
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
      if (strcmp(argv[2], commands[i].name) == 0) {
        char *args[] = {argv[2], "--help", NULL};
        return commands[i].main(2, args);
      }
    fprintf(stderr, "afsim help: unknown command '%s' (see afsim --help)\n", argv[2]);
    return CLI_BAD_INPUT;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return CLI_OK;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("afsim %s\n", afsim_version());
    return CLI_OK;
  }
  if (strcmp(argv[1], "--build-info") == 0) {
    build_info();
    return CLI_OK;
  }
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    if (strcmp(argv[1], commands[i].name) == 0) return commands[i].main(argc - 1, argv + 1);
  fprintf(stderr, "afsim: unknown command '%s' (see afsim --help)\n", argv[1]);
  return CLI_BAD_INPUT;
}
