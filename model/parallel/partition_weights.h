// What a particle costs the DEM, for the METIS partition and its re-partitions
// (PARTITION_CONTACT_WEIGHT, docs/parallel.md "Contacts in the weights").
//
// A substep's cost is the neighbour sweep and the integration of every particle plus the force
// model of every contact. Balancing particles alone left the bottom rank of the settled
// 10^5-particle bed of bench/dem_mpi_scaling (2 ranks, METIS) 14 % more contact evaluations
// (bench/partition_contact_weight/run.sh, K = 0: 114,191 against 129,759) and 6-9 % more
// pair-sweep time (perf record -F 1000 on each rank): the rank above waited for it every
// substep. Fitting the two ranks' sweep samples to a N + b C gives b/a = 0.7; the bench has
// K = 1 balance the contact evaluations to 1.013, and K = 3 or 6 overshoot (1.06, particles
// 1.10). So a particle weighs
//   100 + round(50 K) h,   K = PARTITION_CONTACT_WEIGHT (default 1),
// h its contacts counted in halves: a touching pair gives each of its particles 1 (2 to this
// rank's particle when the partner is a ghost whose pair this rank computes: the rank pays the
// whole pair), a wall contact 2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "des/dem_solver.h"
#include "des/domain.h"
#include "des/particle_store.h"

namespace tribofix::parallel {

// The half-contact counts of rows [0, rows) from their positions alone (the partition at
// start-up, when every rank holds every particle and no list is built): touching pairs
// (centre distance below r_i + r_j) among those rows and contacts with the domain's walls.
std::vector<std::int64_t> touching_half_contacts(const des::ParticleStore& store, std::size_t rows,
                                                 const des::Domain& domain);

// The half-contact counts of the owned rows [0, owned) from the solver's list and wall states
// of the last substep (the re-partitions). Not collective.
std::vector<std::int64_t> listed_half_contacts(des::DemSolver& solver, std::size_t owned);

// Each particle's weight, 100 + round(50 contact_weight) h (contact_weight >= 0).
std::vector<std::int64_t> particle_work(std::span<const std::int64_t> half_contacts, double contact_weight);

}  // namespace tribofix::parallel
