/* afsim/distributed.h - 2D runs distributed over MPI processes (`mpirun -np P afsim run ...`).
 *
 * The grid is split in slabs of rows (FFTW's MPI interface); every process integrates its
 * part of the state with the same driver and stepper as a one-process run: the model's
 * right-hand side does the distributed transforms, error norms are summed over the
 * processes (afsim_system.allreduce_sum), and every evaluation of the right-hand side ends
 * with an agreement, so that a watchdog failure or a stop request on any process stops all
 * of them at the same step. Process 0 does everything else a run does (initial condition,
 * the run file, samples, checkpoints, figures), on the state gathered from the others; the
 * result equals the one-process run to round-off (tests/cli_2d.sh). domain.refine = auto
 * refines and coarsens distributed runs too, with the same decisions on every process
 * (docs/numerics.md, "Adaptive resolution"; tests/cli_mpirefine.sh).
 *
 * MPI is started only by afsim_mpi_start under mpirun (environment OMPI_COMM_WORLD_SIZE >
 * 1), so plain runs never touch MPI. Limits: 2D only; no --lyapunov; one thread per process;
 * process 0 holds the full fields of a sample and the full state (as a one-process run does
 * for its output), the others only their slabs. */
#ifndef AFSIM_DISTRIBUTED_H
#define AFSIM_DISTRIBUTED_H

#include <signal.h>

#include "afsim/config.h"
#include "afsim/pde.h"
#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 when this process was started by mpirun with more than one process (Open MPI sets
 * OMPI_COMM_WORLD_SIZE; PMI_SIZE for other launchers). */
int afsim_mpi_launched(void);

/* For `afsim run` under mpirun: MPI_Init (if not yet done), FFTW's MPI set-up, MPI_Finalize
 * registered at exit, and from then on afsim_simulate distributes its runs over the
 * processes. Does nothing (AFSIM_OK) when not launched by mpirun. */
afsim_status afsim_mpi_start(int *argc, char ***argv, afsim_error *err);

/* Rank of this process and number of processes of a distributed run (0 and 1 otherwise). */
int afsim_mpi_rank(void);
int afsim_mpi_size(void);

/* 1 after afsim_mpi_start with more than one process: afsim_simulate runs distributed. */
int afsim_mpi_distributed(void);

/* The 2D model on this process's slab of the grid (collective: every process calls it).
 * As afsim_pde_create, but the grid, fields and state are the local slab (rows
 * [row0, row0 + nrows) of the [Ny][Nx] grid; afsim_pde_npoints and afsim_pde_state_len are
 * local, afsim_pde_x/y the local points); its system sums error norms over the processes
 * and agrees on the watchdog. A distributed pde serves as a system and for
 * afsim_pde_to_physical / afsim_pde_from_physical of local slabs; afsim_pde_mean and
 * afsim_pde_tail_fraction describe the local modes only. */
afsim_status afsim_pde_new_distributed(afsim_pde **pde, const afsim_pde_opts *opts, afsim_error *err);
/* The same from a finalized config (src/core/pde_config.c). */
afsim_status afsim_pde_create_distributed(afsim_pde **pde, const afsim_config *cfg, afsim_error *err);

/* Rows of the global grid held by this process's slab of a (distributed) pde: 0 and Ny
 * (or 1 in 1D) for a one-process pde. */
void afsim_pde_rows(const afsim_pde *pde, int *row0, int *nrows);

/* Stop requests of a distributed pde: raw is this process's own flag (its signal handler's);
 * when any process's raw flag is set at the agreement that ends an evaluation of the
 * right-hand side, *agreed is set on every process at that same evaluation, so the driver,
 * given agreed as its stop flag, stops after the same step everywhere. No effect on a
 * one-process pde. */
void afsim_pde_set_stop(afsim_pde *pde, volatile sig_atomic_t *raw, volatile sig_atomic_t *agreed);

#ifdef __cplusplus
}
#endif
#endif
