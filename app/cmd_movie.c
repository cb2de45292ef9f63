/* afsim movie: an animation of a field of a run file. The library draws the frames
 * (afsim_movie_frames, PNG, into a temporary directory beside the output); Debian's ffmpeg,
 * run here as a subprocess, encodes them; the movie is written under a temporary name and
 * renamed, and the frames are removed. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "afsim/replot.h"
#include "cli.h"
#include "commands.h"
#include "plot_options.h"

static const char usage[] =
    "usage: afsim movie RUN.h5 -o FILE.mp4|FILE.gif [--fps N] [--field F] [--range LO:HI] [--cmap NAME]\n"
    "                   [--tmin T0] [--tmax T1] [--max-frames N]\n\n"
    "An animation of field F of a run: one frame per sample (at most --max-frames, default 1000: every\n"
    "k-th sample beyond), each with its time stamp and a colour bar; the colour range is the same in\n"
    "every frame (the field's range over the frames, or --range). 2D: heat map; 1D: the profile over x\n"
    "above a colour strip of it. Encoded by ffmpeg (H.264 for .mp4, a palette GIF for .gif).";

typedef struct movie_args {
  const char *run, *out;
  double fps;
  afsim_movie_opts o;
  plot_common common;
} movie_args;

static size_t movie_rows(movie_args *a, cli_opt *rows) {
  const cli_opt head[] = {
      {.name = "-o", .alias = "--output", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->out,
       .help = ".mp4 or .gif (written under a temporary name, then renamed)"},
      {.name = "--fps", .meta = "N", .kind = CLI_OPT_DOUBLE, .dest = &a->fps, .min = CLI_TINY, .max = 240,
       .bad = "must be a number in (0, 240]", .help = "frames per second (default 10)"},
  };
  size_t n = CLI_ROWS_COPY(rows, head);
  n += plot_common_rows(rows + n, &a->common);
  const cli_opt tail[] = {
      {.name = "--max-frames", .meta = "N", .kind = CLI_OPT_LONG, .dest = &a->o.max_frames, .min = 1, .max = 1e18,
       .bad = "must be a whole number >= 1", .help = "at most N frames"},
  };
  return n + CLI_ROWS_COPY(rows + n, tail);
}

/* ffmpeg on PATH (or $AFSIM_FFMPEG) into buf; 0 if there is none. */
static int find_ffmpeg(char *buf, size_t len) {
  const char *env = getenv("AFSIM_FFMPEG");
  if (env && *env) {
    snprintf(buf, len, "%s", env);
    return access(buf, X_OK) == 0;
  }
  const char *path = getenv("PATH");
  if (!path) path = "/usr/bin:/bin";
  while (*path) {
    size_t n = strcspn(path, ":");
    snprintf(buf, len, "%.*s/ffmpeg", (int)n, path);
    if (n && access(buf, X_OK) == 0) return 1;
    path += n + (path[n] == ':');
  }
  return 0;
}

static void remove_dir(const char *dir, long frames) {
  char p[AFSIM_PATH_LEN + 64];
  for (long i = 0; i < frames; i++) {
    snprintf(p, sizeof p, "%s/f%05ld.png", dir, i);
    unlink(p);
  }
  rmdir(dir);
}

/* Run argv (ffmpeg); its exit status, or -1 if it could not be started. */
static int run_program(char *const argv[]) {
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execv(argv[0], argv);
    _exit(127);
  }
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* The output: .mp4 or .gif, a writable place, and ffmpeg to encode it. */
static int movie_validate(const movie_args *a, char *ffmpeg, size_t len) {
  const char *out = a->out;
  if (!a->run) return cli_fail("movie", AFSIM_ERR_INPUT, "no run file (see afsim movie --help)");
  if (!out) return cli_fail("movie", AFSIM_ERR_INPUT, "no output: give -o FILE.mp4 or -o FILE.gif");
  const char *dot = strrchr(out, '.');
  if (!dot || (strcmp(dot, ".gif") != 0 && strcmp(dot, ".mp4") != 0))
    return cli_fail("movie", AFSIM_ERR_INPUT, "-o %s: must end in .mp4 or .gif", out);
  if (strlen(out) > AFSIM_PATH_LEN - 64) return cli_fail("movie", AFSIM_ERR_INPUT, "-o %s: path too long", out);
  if (!cli_dir_writable(out))
    return cli_fail("movie", AFSIM_ERR_INPUT, "%s: its directory does not exist or is not writable", out);
  if (!find_ffmpeg(ffmpeg, len))
    return cli_fail("movie", AFSIM_ERR_RUN, "ffmpeg not found on PATH (Debian: apt-get install ffmpeg)");
  return CLI_OK;
}

/* The frames into a temporary directory beside the output, ffmpeg, the rename. */
static int movie_encode(const movie_args *a, char *ffmpeg) {
  const char *out = a->out, *dot = strrchr(out, '.');
  int gif = strcmp(dot, ".gif") == 0;
  char dir[AFSIM_PATH_LEN], prefix[AFSIM_PATH_LEN + 8], pattern[AFSIM_PATH_LEN + 16], tmp[AFSIM_PATH_LEN + 32];
  snprintf(dir, sizeof dir, "%s.frames-XXXXXX", out);
  if (!mkdtemp(dir)) return cli_fail("movie", AFSIM_ERR_INPUT, "%s: cannot make a frame directory (%s)", dir, strerror(errno));
  snprintf(prefix, sizeof prefix, "%s/f", dir);
  snprintf(pattern, sizeof pattern, "%s/f%%05d.png", dir);
  snprintf(tmp, sizeof tmp, "%s.tmp-%ld%s", out, (long)getpid(), dot);
  long frames = 0;
  afsim_error err;
  if (afsim_movie_frames(a->run, &a->o, prefix, &frames, &err) != AFSIM_OK) {
    remove_dir(dir, frames);
    return cli_fail_err("movie", &err);
  }
  char rate[32];
  snprintf(rate, sizeof rate, "%.6g", a->fps);
  char *mp4[] = {ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-framerate", rate, "-i", pattern,
                 "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4", tmp, NULL};
  char *gifv[] = {ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-framerate", rate, "-i", pattern,
                  "-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse", "-f", "gif", tmp, NULL};
  int rc = run_program(gif ? gifv : mp4);
  remove_dir(dir, frames);
  if (rc != 0) {
    unlink(tmp);
    return cli_fail("movie", AFSIM_ERR_RUN, "ffmpeg failed (exit %d) encoding %ld frames into %s", rc, frames, out);
  }
  if (rename(tmp, out) != 0) {
    int e = errno;
    unlink(tmp);
    return cli_fail("movie", AFSIM_ERR_IO, "%s: cannot rename to %s (%s)", tmp, out, strerror(e));
  }
  fprintf(stderr, "afsim movie: %ld frames at %s fps -> %s\n", frames, rate, out);
  return CLI_OK;
}

int cmd_movie(int argc, char **argv) {
  movie_args a = {.fps = 10};
  afsim_movie_defaults(&a.o);
  PLOT_COMMON_FROM(a.common, a.o);
  cli_opt rows[16];
  cli_spec spec = {.cmd = "movie", .usage = usage, .opts = rows, .nopts = movie_rows(&a, rows),
                   .footer = "exit codes: 0 ok, 1 encoding failed (or no ffmpeg), 2 bad input (nothing is written)",
                   .positional = plot_take_run, .positional_ctx = &a.run};
  int help, rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help) return rc;
  PLOT_COMMON_TO(a.o, a.common);
  char ffmpeg[AFSIM_PATH_LEN];
  if ((rc = movie_validate(&a, ffmpeg, sizeof ffmpeg)) != CLI_OK) return rc;
  return movie_encode(&a, ffmpeg);
}
