#pragma once
// The view-factor rows shared over MPI ranks when the tool runs under mpirun
// (Open MPI sets OMPI_COMM_WORLD_SIZE): MPI is initialised on first use and
// finalised at exit. Without MPI support in the build, or outside mpirun,
// there is one rank.

#include <memory>

#include "lcts/viewfactor/viewfactors.h"

namespace radiosity::cmd {

/// The MPI ranks of this run, or null for a single process.
const lcts::RowExchange* mpi_ranks();

/// 0 for a single process, else this process's MPI rank.
int mpi_rank();

}  // namespace radiosity::cmd
