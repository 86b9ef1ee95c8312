// The exchanges of a distributed run, at their places in the step. A run on one process owns every
// grid block (grid::Grid::role is BlockRole::owned for every slot) and every particle, so each is a
// no-op here; the MPI issue fills them in
// (../shared/reference/mpi-design-brief.md, DESIGN-NOTES.md: the grid block is the unit).
#pragma once
#include "materia/solver/simulation.hpp"

namespace materia::solver::halo {

/// After P2G: each ghost block's partial sums go to the block's owner and are added there in the
/// fixed global (colour, bin key) order, so that the sums do not depend on the rank count.
template <int D>
void sum_partials_into_owners(Simulation<D>&) {}

/// Before G2P: the owners' updated node velocities are copied to the ranks that hold the block as
/// a ghost.
template <int D>
void copy_velocities_to_ghosts(Simulation<D>&) {}

/// At the end of the step: particles that moved into a block owned elsewhere go to its owner.
template <int D>
void migrate_particles(Simulation<D>&) {}

}  // namespace materia::solver::halo
