/* Configuration: defaults, INI files, --set, bare keys, derived defaults, validation,
 * and the resolved INI text round trip. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/config.h"
#include "afsim/init.h"
#include "afsim/spectral.h"
#include "afsim/stepper.h"
#include "testutil.h"

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

static void test_defaults(void) {
  afsim_config c;
  afsim_error err;
  afsim_config_defaults(&c);
  CHECK(afsim_config_finalize(&c, &err) == AFSIM_OK);
  CHECK(c.model.Pe == 18 && c.model.R == 1 && c.model.alpha == 0.1 && c.model.beta == 3);
  CHECK(c.model.AS == 3 && c.model.IS == 3);
  CHECK(c.domain.L == 150 && c.domain.N == 512 && c.domain.dealias == 0);
  CHECK(c.time.T == 200 && strcmp(c.time.scheme, "adaptive") == 0 && c.time.rtol == 1e-6 && c.time.atol == 1e-9);
  CHECK(c.time.dt == 1e-3);
  CHECK(c.init.x0 == 75 && c.init.width == 1 && c.init.amp == 0.01);
  CHECK(c.output.every == 0.5 && strcmp(c.output.file, "run.h5") == 0);
}

static void test_derived(void) {
  afsim_config c;
  afsim_error err;
  afsim_config_defaults(&c);
  CHECK(afsim_config_set(&c, "A0=2", &err) == AFSIM_OK);
  CHECK(afsim_config_set(&c, "time.scheme=imex-euler", &err) == AFSIM_OK);
  CHECK(afsim_config_set(&c, "domain.L=10", &err) == AFSIM_OK);
  CHECK(afsim_config_finalize(&c, &err) == AFSIM_OK);
  CHECK(c.model.AS == 6 && c.model.IS == 3);
  CHECK(c.time.dt == 1e-4);
  CHECK(c.init.x0 == 5);
  afsim_config_defaults(&c);
  afsim_config_set(&c, "scheme=etdrk4", &err);
  afsim_config_set(&c, "model.AS=1.5", &err);
  CHECK(afsim_config_finalize(&c, &err) == AFSIM_OK);
  CHECK(c.time.dt == 1e-2 && c.model.AS == 1.5);
}

static void expect_bad(const char *assignment, const char *fragment) {
  afsim_config c;
  afsim_error err;
  afsim_config_defaults(&c);
  afsim_status st = afsim_config_set(&c, assignment, &err);
  if (st == AFSIM_OK) st = afsim_config_finalize(&c, &err);
  CHECK_MSG(st == AFSIM_ERR_INPUT, "'%s' was accepted", assignment);
  CHECK_MSG(strstr(err.msg, fragment) != NULL, "'%s': message '%s' lacks '%s'", assignment, err.msg, fragment);
}

static void test_validation(void) {
  expect_bad("model.alpha=-1", "model.alpha");
  expect_bad("model.alpha=0", "must be > 0");
  expect_bad("domain.L=0", "domain.L");
  expect_bad("domain.N=7", "even");
  expect_bad("domain.N=6", "even and >= 8");
  expect_bad("domain.N=513", "domain.N");
  expect_bad("time.T=-1", "time.T");
  expect_bad("time.dt=0", "time.dt");
  expect_bad("time.rtol=0", "time.rtol");
  expect_bad("output.every=0", "output.every");
  expect_bad("init.amp=-0.1", "init.amp");
  expect_bad("model.Pe=nan", "finite");
  expect_bad("model.Pe=inf", "finite");
  expect_bad("model.Pe=1e999", "model.Pe");
  expect_bad("model.Pe=abc", "not a number");
  expect_bad("domain.N=12.5", "not an integer");
  expect_bad("model.stress=cubic", "saturating or linear");
  expect_bad("domain.dealias=1/2", "none or 2/3");
  expect_bad("time.scheme=euler", "time.scheme = 'euler': must be imex-euler, etdrk4, adaptive, lawson-rk4 or lawson-bs32");
  expect_bad("init.type=wave", "init.type = 'wave': must be gauss, gauss2, mode, random or file");
  expect_bad("model.nope=1", "unknown key 'nope'");
  expect_bad("physics.Pe=1", "unknown section 'physics'");
  expect_bad("bogus=1", "unknown key 'bogus'");
  expect_bad("file=x.h5", "several sections");
  expect_bad("Pe", "SECTION.KEY=VALUE");
  expect_bad("domain.dim=3", "1 or 2");
  expect_bad("init.type=file", "init.file");
}

static void test_files(void) {
  char path[512], text_path[512];
  snprintf(path, sizeof path, "%s/test_config_%d.ini", test_tmpdir(), (int)getpid());
  write_file(path, "; a comment\n[model]\nPe = 35\nbeta = 1.2 ; inline\n[domain]\nN = 256\ndealias = 2/3\n[time]\nscheme = etdrk4\n");
  afsim_config c;
  afsim_error err;
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_OK);
  CHECK(afsim_config_set(&c, "Pe=36", &err) == AFSIM_OK); /* --set after the file wins */
  CHECK(afsim_config_finalize(&c, &err) == AFSIM_OK);
  CHECK(c.model.Pe == 36 && c.model.beta == 1.2 && c.domain.N == 256 && c.domain.dealias == 1);
  CHECK(c.time.dt == 1e-2);
  /* resolved INI text parses back to the same configuration */
  char *ini = afsim_config_to_ini(&c);
  CHECK(ini != NULL);
  afsim_config d;
  afsim_config_defaults(&d);
  CHECK(afsim_config_load_string(&d, ini, &err) == AFSIM_OK);
  CHECK(afsim_config_finalize(&d, &err) == AFSIM_OK);
  for (int i = 0; i < afsim_config_key_count(); i++) {
    char a[2048], b[2048];
    afsim_config_value_text(&c, i, a, sizeof a);
    afsim_config_value_text(&d, i, b, sizeof b);
    CHECK_MSG(strcmp(a, b) == 0, "key %s.%s: %s vs %s", afsim_config_key(i)->section, afsim_config_key(i)->name, a, b);
  }
  free(ini);
  /* bad files */
  write_file(path, "[model]\nPe = 35\nwhat = 1\n");
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
  CHECK(strstr(err.msg, ":3:") != NULL && strstr(err.msg, "what") != NULL);
  write_file(path, "[model\nPe = 35\n");
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
  write_file(path, "[solver]\nx = 1\n");
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
  CHECK(strstr(err.msg, "solver") != NULL);
  {
    char longline[400];
    memset(longline, 'x', 250);
    longline[0] = '#';
    snprintf(longline + 250, sizeof longline - 250, "\n[model]\nPe = 3\n");
    write_file(path, longline);
    afsim_config_defaults(&c);
    CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
    CHECK(strstr(err.msg, ":1: line longer") != NULL);
  }
  snprintf(text_path, sizeof text_path, "%s/does/not/exist.ini", test_tmpdir());
  CHECK(afsim_config_load_file(&c, text_path, &err) == AFSIM_ERR_INPUT);
  CHECK(strstr(err.msg, "cannot read") != NULL);
  remove(path);
}

/* Keys that would have no effect on the run are refused, naming what to use instead;
 * a stored configuration (every key, load_string) is not refused. */
static void test_effect(void) {
  expect_bad("domain.Nx=64", "domain.N");
  expect_bad("domain.Ly=3", "has no effect in a 1D run");
  expect_bad("model.eps=1", "model.eps has no effect");
  expect_bad("output.movie=m", "output.movie");
  expect_bad("fftw.threads=2", "serial");
  expect_bad("init.seed=3", "read by init.type = gauss2,random");
  expect_bad("init.n=3", "init.type = mode");
  expect_bad("init.file=x.h5", "init.file has no effect");
  afsim_config c;
  afsim_error err;
  const char *two_d[][2] = {{"domain.dim=2", "domain.N=64"}, {"domain.dim=2", "domain.L=10"},
                            {"time.scheme=etdrk4", "time.rtol=1e-3"}, {"time.scheme=imex-euler", "time.atol=1e-3"}};
  const char *want[] = {"domain.Nx and domain.Ny", "domain.Lx and domain.Ly", "time.rtol has no effect", "time.atol"};
  for (int q = 0; q < 4; q++) {
    afsim_config_defaults(&c);
    CHECK(afsim_config_set(&c, two_d[q][0], &err) == AFSIM_OK && afsim_config_set(&c, two_d[q][1], &err) == AFSIM_OK);
    CHECK_MSG(afsim_config_finalize(&c, &err) == AFSIM_ERR_INPUT && strstr(err.msg, want[q]), "%s %s: %s", two_d[q][0],
              two_d[q][1], err.msg);
  }
  /* what is used is accepted */
  afsim_config_defaults(&c);
  CHECK(afsim_config_set(&c, "domain.dim=2", &err) == AFSIM_OK && afsim_config_set(&c, "domain.Nx=64", &err) == AFSIM_OK &&
        afsim_config_set(&c, "model.eps=1", &err) == AFSIM_OK && afsim_config_set(&c, "fftw.threads=2", &err) == AFSIM_OK);
  CHECK(afsim_config_finalize(&c, &err) == AFSIM_OK);
  afsim_config_defaults(&c);
  CHECK(afsim_config_set(&c, "init.type=random", &err) == AFSIM_OK && afsim_config_set(&c, "init.seed=4", &err) == AFSIM_OK);
  CHECK(afsim_config_finalize(&c, &err) == AFSIM_OK);
  /* the stored text of a 1D run lists the 2D keys too: it loads */
  afsim_config_defaults(&c);
  CHECK(afsim_config_finalize(&c, &err) == AFSIM_OK);
  char *ini = afsim_config_to_ini(&c);
  afsim_config d;
  afsim_config_defaults(&d);
  CHECK(ini && afsim_config_load_string(&d, ini, &err) == AFSIM_OK && afsim_config_finalize(&d, &err) == AFSIM_OK);
  free(ini);
  /* ... but a key given on top of it is checked */
  CHECK(afsim_config_set(&d, "domain.Nx=32", &err) == AFSIM_OK && afsim_config_finalize(&d, &err) == AFSIM_ERR_INPUT);
}

/* Suggestions for unknown keys; duplicate keys, inline comments, unclosed headers. */
static void test_mistakes(void) {
  expect_bad("model.Pee=1", "did you mean model.Pe?");
  expect_bad("pe=1", "did you mean model.Pe?");
  expect_bad("domain.nx=1", "did you mean domain.Nx?");
  expect_bad("time.shceme=x", "did you mean time.scheme?");
  expect_bad("zzzzzz=1", "unknown key 'zzzzzz'");
  afsim_config c;
  afsim_error err;
  afsim_config_defaults(&c);
  CHECK(afsim_config_set(&c, "qqqqqq=1", &err) == AFSIM_ERR_INPUT && !strstr(err.msg, "did you mean"));
  char path[512];
  snprintf(path, sizeof path, "%s/test_config_m_%d.ini", test_tmpdir(), (int)getpid());
  write_file(path, "[model]\nPe = 35 # hash comment\nR = 2 ; semicolon comment\n[output]\nfile = a#b.h5\n");
  afsim_config_defaults(&c);
  CHECK_MSG(afsim_config_load_file(&c, path, &err) == AFSIM_OK, "%s", err.msg);
  CHECK(c.model.Pe == 35 && c.model.R == 2 && strcmp(c.output.file, "a#b.h5") == 0);
  write_file(path, "[model]\nPe = 35\nR = 2\n\n[time]\nT = 3\n[model]\nPe = 36\n");
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
  CHECK_MSG(strstr(err.msg, ":8:") && strstr(err.msg, "model.Pe is given twice (lines 2 and 8)"), "%s", err.msg);
  write_file(path, "# x\n[model\nPe = 35\n");
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
  CHECK_MSG(strstr(err.msg, ":2:") && strstr(err.msg, "'[model' is not closed"), "%s", err.msg);
  write_file(path, "Pe = 35\n");
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
  CHECK_MSG(strstr(err.msg, ":1:") && strstr(err.msg, "outside any [section]"), "%s", err.msg);
  write_file(path, "[output]\nsnapshots = 1,\n   2\n");
  afsim_config_defaults(&c);
  CHECK(afsim_config_load_file(&c, path, &err) == AFSIM_ERR_INPUT);
  CHECK_MSG(strstr(err.msg, ":3:") && strstr(err.msg, "one line"), "%s", err.msg);
  remove(path);
}

static void test_lookup(void) {
  afsim_error err;
  CHECK(afsim_config_find_key("model.Pe", &err) >= 0);
  CHECK(afsim_config_find_key("Pe", &err) == afsim_config_find_key("model.Pe", &err));
  CHECK(afsim_config_find_key("file", &err) < 0);
  int i = afsim_config_find_key("domain.N", &err);
  afsim_config c;
  afsim_config_defaults(&c);
  CHECK(afsim_config_value_double(&c, i) == 512);
  char *help = afsim_config_help_text();
  CHECK(help && strstr(help, "Pe") && strstr(help, "[domain]"));
  free(help);
}

/* The names of a choice key, from its registry: each is accepted and reads back as given,
 * and a bad value's error lists them all (the lists built here from the registries). */
static void check_choice(const char *key, const char *const *names, int n) {
  afsim_error err;
  int i = afsim_config_find_key(key, &err);
  CHECK(i >= 0 && afsim_config_key(i)->type == AFSIM_KEY_CHOICE && afsim_config_key(i)->choice);
  char list[512] = "";
  for (int q = 0; q < n; q++) {
    afsim_config c;
    afsim_config_defaults(&c);
    CHECK_MSG(afsim_config_set_value(&c, key, names[q], &err) == AFSIM_OK, "%s = %s: %s", key, names[q], err.msg);
    char text[64];
    afsim_config_value_text(&c, i, text, sizeof text);
    CHECK_MSG(strcmp(text, names[q]) == 0, "%s = %s reads back as %s", key, names[q], text);
    snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", q == 0 ? "" : q == n - 1 ? " or " : ", ", names[q]);
  }
  afsim_config c;
  afsim_config_defaults(&c);
  char want[600];
  snprintf(want, sizeof want, "%s = 'bogus': must be %s", key, list);
  CHECK_MSG(afsim_config_set_value(&c, key, "bogus", &err) == AFSIM_ERR_INPUT && strcmp(err.msg, want) == 0, "%s: %s", key,
            err.msg);
  /* written into the structure directly, a bad text choice is refused by finalize */
  if (!afsim_config_key(i)->choice->stored_as_index) {
    afsim_config_defaults(&c);
    char *field = NULL;
    if (strcmp(key, "time.scheme") == 0) field = c.time.scheme;
    if (strcmp(key, "init.type") == 0) field = c.init.type;
    if (field) {
      snprintf(field, AFSIM_NAME_LEN, "bogus");
      CHECK(afsim_config_finalize(&c, &err) == AFSIM_ERR_INPUT && strcmp(err.msg, want) == 0);
    }
  }
}

static void test_choices(void) {
  const char *schemes[16], *inits[16], *planners[8];
  int ns = 0, ni = 0, np = 0;
  for (; afsim_stepper_at(ns); ns++) schemes[ns] = afsim_stepper_at(ns)->name;
  for (; afsim_init_at(ni); ni++) inits[ni] = afsim_init_at(ni)->name;
  for (; afsim_spectral_planner_name(np); np++) planners[np] = afsim_spectral_planner_name(np);
  CHECK(ns >= 4 && ni >= 5 && np == 3);
  check_choice("time.scheme", schemes, ns);
  check_choice("init.type", inits, ni);
  check_choice("fftw.planner", planners, np);
  const char *stress[] = {"saturating", "linear"}, *dealias[] = {"none", "2/3"}, *refine[] = {"auto", "off"};
  check_choice("model.stress", stress, 2);
  check_choice("domain.dealias", dealias, 2);
  check_choice("domain.refine", refine, 2);
  /* every registered scheme, lawson-rk4 among them, is a value; aliases too */
  afsim_config c;
  afsim_error err;
  afsim_config_defaults(&c);
  CHECK(afsim_config_set(&c, "time.scheme=lawson-rk4", &err) == AFSIM_OK && afsim_config_finalize(&c, &err) == AFSIM_OK);
  CHECK(afsim_config_set(&c, "time.scheme = lawson-dp54 ", &err) == AFSIM_OK && strcmp(c.time.scheme, "lawson-dp54") == 0);
  CHECK(afsim_config_set(&c, "domain.dealias=0", &err) == AFSIM_OK && c.domain.dealias == 0);
  CHECK(afsim_config_set(&c, "domain.dealias= 2/3", &err) == AFSIM_OK && c.domain.dealias == 1);
  CHECK(afsim_config_set(&c, "model.stress=linear", &err) == AFSIM_OK && c.model.stress == AFSIM_STRESS_LINEAR);
  CHECK(afsim_config_value_double(&c, afsim_config_find_key("model.stress", NULL)) == 1);
  CHECK(isnan(afsim_config_value_double(&c, afsim_config_find_key("time.scheme", NULL))));
  /* --help lists the names from the registries */
  char *help = afsim_config_help_text();
  CHECK(help && strstr(help, "imex-euler | etdrk4 | adaptive | lawson-rk4") &&
        strstr(help, "initial condition: gauss | gauss2 | mode | random | file") &&
        strstr(help, "stress function: saturating | linear"));
  free(help);
}

/* The keys that may change on --resume: the table's resumable column. */
static void test_resumable(void) {
  const char *want[] = {"time.T", "output.file", "output.png", "output.snapshots", "output.movie", "output.max_size",
                        "fftw.planner", "fftw.wisdom", "fftw.threads"};
  int count = 0;
  for (int i = 0; i < afsim_config_key_count(); i++) {
    const afsim_key_info *k = afsim_config_key(i);
    char name[96];
    snprintf(name, sizeof name, "%s.%s", k->section, k->name);
    int listed = 0;
    for (size_t q = 0; q < sizeof want / sizeof want[0]; q++) listed |= strcmp(name, want[q]) == 0;
    CHECK_MSG(!!k->resumable == listed, "%s resumable = %d", name, k->resumable);
    count += k->resumable != 0;
  }
  CHECK(count == 9);
}

int main(void) {
  test_choices();
  test_resumable();
  test_defaults();
  test_effect();
  test_mistakes();
  test_derived();
  test_validation();
  test_files();
  test_lookup();
  return TEST_SUMMARY();
}
