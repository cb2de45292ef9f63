/* The model of a configuration (afsim/pde.h): the run layer turns [model], [domain] and
 * [fftw] into the model's options, so that the model never reads the configuration. */
#include "afsim/config.h"
#include "afsim/distributed.h"
#include "afsim/pde.h"
#include "afsim/spectral.h"

void afsim_pde_opts_from_config(const afsim_config *cfg, afsim_pde_opts *o) {
  int two_d = cfg->domain.dim == 2;
  *o = (afsim_pde_opts){
      .model = cfg->model,
      .grid = {.dim = cfg->domain.dim,
               .nx = two_d ? cfg->domain.Nx : cfg->domain.N,
               .ny = two_d ? cfg->domain.Ny : 1,
               .lx = two_d ? cfg->domain.Lx : cfg->domain.L,
               .ly = two_d ? cfg->domain.Ly : 1,
               .dealias = cfg->domain.dealias,
               .planner = afsim_spectral_planner_flags(cfg->fftw.planner),
               .threads = cfg->fftw.threads},
      .wisdom = cfg->fftw.wisdom,
  };
}

afsim_status afsim_pde_create(afsim_pde **pde, const afsim_config *cfg, afsim_error *err) {
  afsim_pde_opts o;
  afsim_pde_opts_from_config(cfg, &o);
  return afsim_pde_new(pde, &o, err);
}

afsim_status afsim_pde_create_distributed(afsim_pde **pde, const afsim_config *cfg, afsim_error *err) {
  afsim_pde_opts o;
  afsim_pde_opts_from_config(cfg, &o);
  return afsim_pde_new_distributed(pde, &o, err);
}
