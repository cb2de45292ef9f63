/* Built with -DAFSIM_MPI=OFF (cmake/mpi.cmake): no distributed back-end. Takes the place of
 * spectral_mpi.c, so that afsim/spectral.h is the same in every build. */
#include "afsim/spectral.h"

afsim_status afsim_spectral_create_distributed(afsim_spectral **out, const afsim_spectral_opts *o, afsim_error *err) {
  (void)o;
  *out = NULL;
  return afsim_error_set(err, AFSIM_ERR_INPUT,
                         "spectral: this afsim was built without MPI (-DAFSIM_MPI=OFF): no distributed grids");
}
