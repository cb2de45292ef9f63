/* The registry of time-steppers: the one place that lists their names. */
#include <stdlib.h>
#include <string.h>

#include "afsim/stepper.h"


static const afsim_stepper_type *const registry[] = {
    &afsim_stepper_imex_euler,
    &afsim_stepper_etdrk4,
    &afsim_stepper_lawson_dp54,
    &afsim_stepper_lawson_rk4,
    &afsim_stepper_lawson_bs32,
};

static const struct { const char *alias, *name; } aliases[] = {
    {"lawson-dp54", "adaptive"},
    {"semi-implicit", "imex-euler"},
};

#define NREG ((int)(sizeof registry / sizeof registry[0]))

int afsim_stepper_count(void) { return NREG; }
const afsim_stepper_type *afsim_stepper_at(int i) { return (i >= 0 && i < NREG) ? registry[i] : NULL; }

const afsim_stepper_type *afsim_stepper_lookup(const char *name) {
  if (!name) return NULL;
  for (size_t a = 0; a < sizeof aliases / sizeof aliases[0]; a++)
    if (strcmp(name, aliases[a].alias) == 0) name = aliases[a].name;
  for (int i = 0; i < NREG; i++)
    if (strcmp(registry[i]->name, name) == 0) return registry[i];
  return NULL;
}

char *afsim_stepper_names(void) {
  size_t len = 1;
  for (int i = 0; i < NREG; i++) len += strlen(registry[i]->name) + 2;
  char *s = malloc(len);
  if (!s) return NULL;
  s[0] = '\0';
  for (int i = 0; i < NREG; i++) {
    if (i) strcat(s, ", ");
    strcat(s, registry[i]->name);
  }
  return s;
}

afsim_status afsim_system_eval(const afsim_system *sys, double t, const double *u, double *nu, afsim_error *err) {
  if (sys->rhs_count) (*sys->rhs_count)++;
  return sys->nonlinear(sys->ctx, t, u, nu, err);
}
