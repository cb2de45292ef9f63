/* afsim/config.h - every parameter of a run, read from INI files and --set overrides.
 *
 * One table (src/base/config.c) lists every key: its section, name, type, default,
 * allowed range, a one-line description, for a choice the registry that names its values,
 * and whether it may change on --resume. Parsing, `--set`, validation, the resolved INI
 * text stored in output files, the HDF5 attributes and `--help` all walk that table, so
 * adding a parameter is one line there plus a field here.
 *
 * Keys are written SECTION.KEY (e.g. "model.Pe"); a bare KEY ("Pe") is accepted where
 * exactly one section has it. Names are case-sensitive, as in the paper (Pe, R, AS). */
#ifndef AFSIM_CONFIG_H
#define AFSIM_CONFIG_H

#include <stddef.h>

#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AFSIM_PATH_LEN 1024
#define AFSIM_NAME_LEN 32

typedef enum afsim_stress_kind {
  AFSIM_STRESS_SATURATING = 0, /* f = (1+beta) A/(A+AS) + (1-beta) I/(I+IS), paper Eq. (6) */
  AFSIM_STRESS_LINEAR = 1      /* f = (1+beta) A/AS + (1-beta) I/IS, paper appendix */
} afsim_stress_kind;

/* [model] - dimensionless parameters of Eqs. (7)-(9) and Sec. 5. */
typedef struct afsim_model_params {
  double Pe;     /* Peclet number sigma_0/(gamma D) */
  double R;      /* scaled logistic growth rate */
  double alpha;  /* D_I / D_A */
  double beta;   /* asymmetry of the stress regulation */
  double A0, I0; /* homogeneous state */
  double AS, IS; /* saturation concentrations (default 3 A0, 3 I0) */
  double eps;    /* 2D only: eta_v / eta; kappa = 1 + eps */
  afsim_stress_kind stress;
} afsim_model_params;

/* [domain] - periodic box and its grid. */
typedef struct afsim_domain_params {
  int dim;       /* 1 or 2 */
  double L;      /* 1D length; grid x_j = j L / N */
  int N;         /* 1D number of grid points (even, >= 8) */
  double Lx, Ly; /* 2D lengths */
  int Nx, Ny;    /* 2D grid (even, >= 8) */
  int dealias;   /* 0: none (paper), 1: 2/3 rule */
  char refine[AFSIM_NAME_LEN]; /* "auto": the grid follows the field (docs/numerics.md); "off": fixed */
  double refine_tol;           /* refine when a spectral tail fraction of A or I exceeds this */
  int N_max;                   /* largest grid per direction (0: 16 N in 1D, 4 Nx / 4 Ny in 2D) */
} afsim_domain_params;

/* [time] */
typedef struct afsim_time_params {
  double T;                     /* final time */
  double dt;                    /* fixed step, or first guess for adaptive */
  char scheme[AFSIM_NAME_LEN];  /* a registered stepper name, see afsim_stepper_lookup() */
  double rtol, atol;            /* adaptive error control */
} afsim_time_params;

/* [init] */
typedef struct afsim_init_params {
  char type[AFSIM_NAME_LEN]; /* a name of the registry of initial conditions (afsim/init.h) */
  double amp;
  double x0, y0;             /* bump centre (default: centre of the domain) */
  double x1, y1;             /* gauss2: second bump (default: random sites from seed) */
  double width;
  int n, m;                  /* mode numbers */
  long seed;
  char file[AFSIM_PATH_LEN];
  double time;               /* file: sample time to start from (default: last) */
} afsim_init_params;

/* [output] */
typedef struct afsim_output_params {
  char file[AFSIM_PATH_LEN];
  double every;                     /* sampling interval (time units) */
  int N;                            /* 1D: points of the stored samples (0: domain.N) */
  int Nx, Ny;                       /* 2D: likewise (0: domain.Nx, domain.Ny) */
  char png[AFSIM_PATH_LEN];         /* kymograph figure ("" = none) */
  char snapshots[AFSIM_PATH_LEN];   /* 2D: comma-separated times for heat-map panels */
  double section_y;                 /* 2D: y of the horizontal-section kymograph */
  char movie[AFSIM_PATH_LEN];       /* 2D: prefix of numbered PNG frames ("" = none) */
  int compress;                     /* run files: deflate level 0..9 of the fields (shuffle first; 0 = none) */
  char fields[AFSIM_NAME_LEN];      /* run files: fields stored, "A,I" (+ "v"; 2D "u,v"; see afsim_output_fields) */
  double max_size;                  /* refuse runs whose file would exceed this many bytes (--force) */
} afsim_output_params;

/* [fftw] - how transforms are planned (results are deterministic for a given planner). */
typedef struct afsim_fftw_params {
  char planner[AFSIM_NAME_LEN];  /* estimate (default), measure, patient */
  char wisdom[AFSIM_PATH_LEN];   /* wisdom file to import/export ("" = none) */
  int threads;                   /* FFTW + OpenMP threads (2D); 1D runs are serial */
} afsim_fftw_params;

#define AFSIM_MAX_KEYS 64

typedef struct afsim_config {
  afsim_model_params model;
  afsim_domain_params domain;
  afsim_time_params time;
  afsim_init_params init;
  afsim_output_params output;
  afsim_fftw_params fftw;
  unsigned char is_set[AFSIM_MAX_KEYS]; /* key i was given explicitly (file or --set) */
} afsim_config;

typedef enum afsim_key_type {
  AFSIM_KEY_DOUBLE,
  AFSIM_KEY_INT,
  AFSIM_KEY_LONG,
  AFSIM_KEY_STRING,
  AFSIM_KEY_CHOICE  /* one of a list of names (afsim_key_info.choice) */
} afsim_key_type;

/* The allowed values of a choice key (time.scheme, init.type, model.stress, ...). The names
 * come from the registry that owns them (the steppers' of afsim/stepper.h, the initial
 * conditions' of afsim/init.h, ...), so a new entry there is a new allowed value here, in
 * parsing, in the error that lists the names and in --help. */
typedef struct afsim_choice {
  const char *(*name)(int i);                 /* the i-th name, NULL past the last */
  const char *(*alias)(const char *value);    /* the name another spelling stands for, or NULL (may be NULL) */
  int stored_as_index;                        /* 1: the field is an int, the index of the name (model.stress,
                                                 domain.dealias); 0: the text as given */
} afsim_choice;

/* Description of one key (read-only view of the table). */
typedef struct afsim_key_info {
  const char *section;
  const char *name;
  afsim_key_type type;
  const char *default_text; /* as shown by --help ("3 A0" for derived defaults) */
  const char *help;         /* one line: meaning and allowed values (a choice: without the names) */
  const afsim_choice *choice; /* AFSIM_KEY_CHOICE: the allowed names; else NULL */
  int resumable;            /* 1: may differ from the stored run when it is resumed (afsim run --resume) */
} afsim_key_info;

/* Index of value among the names of a choice (aliases resolved; surrounding blanks
 * ignored); -1 if it is none of them. */
int afsim_choice_index(const afsim_choice *choice, const char *value);

/* The names of a choice as "a, b or c" (sep NULL) or joined by sep (e.g. " | "), in buf. */
void afsim_choice_list(const afsim_choice *choice, const char *sep, char *buf, size_t len);

/* The help line of key i: its help text, and for a choice ": " and its names joined by " | ". */
void afsim_config_key_help(int i, char *buf, size_t len);

/* Fill cfg with the defaults (nothing marked as set). */
void afsim_config_defaults(afsim_config *cfg);

/* Read an INI file (libinih) into cfg. Unknown sections or keys and unparsable values
 * are AFSIM_ERR_INPUT naming file, line, key and value; an unreadable file likewise. */
afsim_status afsim_config_load_file(afsim_config *cfg, const char *path, afsim_error *err);

/* Parse an INI document held in memory (e.g. the `config` attribute of a run file). */
afsim_status afsim_config_load_string(afsim_config *cfg, const char *text, afsim_error *err);

/* Apply one "SECTION.KEY=VALUE" or "KEY=VALUE" assignment. */
afsim_status afsim_config_set(afsim_config *cfg, const char *assignment, afsim_error *err);

/* Set one key (dotted or unique bare name) from its text value. */
afsim_status afsim_config_set_value(afsim_config *cfg, const char *key, const char *value,
                                    afsim_error *err);

/* Resolve derived defaults (AS = 3 A0, IS = 3 I0, dt by scheme, bump centre = centre,
 * ...) and check every value against its allowed range. Must be called once after
 * loading and before use; calling it again is harmless. */
afsim_status afsim_config_finalize(afsim_config *cfg, afsim_error *err);

/* Index of a key given as "SECTION.KEY" or a unique bare "KEY"; -1 if unknown or
 * ambiguous (err says which). */
int afsim_config_find_key(const char *key, afsim_error *err);

/* Number of keys in the table, and the description of key i. */
int afsim_config_key_count(void);
const afsim_key_info *afsim_config_key(int i);

/* Text of the value of key i in cfg (as it would be written in an INI file). */
void afsim_config_value_text(const afsim_config *cfg, int i, char *buf, size_t len);

/* Numeric value of key i (ints converted; strings give NAN). */
double afsim_config_value_double(const afsim_config *cfg, int i);

/* The resolved configuration as INI text; caller frees with free(). NULL on no memory. */
char *afsim_config_to_ini(const afsim_config *cfg);

/* Write the key table (section, key, default, help) as text for --help; caller frees. */
char *afsim_config_help_text(void);

/* Fields a run file stores (output.fields): A and I, the velocity components. */
#define AFSIM_FIELD_A 1u
#define AFSIM_FIELD_I 2u
#define AFSIM_FIELD_VX 4u /* velocity along x: dataset "v" in 1D, "u" in 2D */
#define AFSIM_FIELD_VY 8u /* 2D: velocity along y, dataset "v" */

/* Parse an output.fields list for a run of dimension dim: comma-separated A, I, v (1D:
 * the velocity; 2D: its y component), u (2D: the x component) and velocity (every
 * component). A is required (every reader, figure and analysis uses it). *mask receives
 * AFSIM_FIELD_* bits. AFSIM_ERR_INPUT naming the bad entry. */
afsim_status afsim_output_fields(const char *text, int dim, unsigned *mask, afsim_error *err);

/* Number of mesh points, the grid spacing helpers for 1D/2D. */
static inline int afsim_config_npoints(const afsim_config *c) {
  return c->domain.dim == 2 ? c->domain.Nx * c->domain.Ny : c->domain.N;
}

/* Grid of the stored samples in direction d (0 = x, 1 = y; 1 for y in 1D): output.N, Nx, Ny. */
static inline int afsim_config_output_n(const afsim_config *c, int d) {
  if (c->domain.dim == 2) return d == 0 ? (c->output.Nx ? c->output.Nx : c->domain.Nx) : (c->output.Ny ? c->output.Ny : c->domain.Ny);
  return d == 0 ? (c->output.N ? c->output.N : c->domain.N) : 1;
}

/* Largest solver grid in direction d under domain.refine = auto. */
static inline int afsim_config_n_max(const afsim_config *c, int d) {
  int n0 = c->domain.dim == 2 ? (d == 0 ? c->domain.Nx : c->domain.Ny) : (d == 0 ? c->domain.N : 1);
  if (c->domain.dim == 1 && d == 1) return 1;
  int cap = c->domain.N_max > 0 ? c->domain.N_max : (c->domain.dim == 2 ? 4 : 16) * n0, n = n0;
  while (2 * n <= cap) n *= 2;
  return n;
}

#ifdef __cplusplus
}
#endif
#endif
