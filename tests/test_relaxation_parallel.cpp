// Relaxation is rank-count invariant: the same scene relaxed on all ranks of MPI_COMM_WORLD and on
// rank 0 alone takes the same number of iterations and ends in bit-identical particle states
// (the convergence test uses order-independent sums, so it stops at the same iteration on any
// number of ranks). Run under mpiexec with 2 and 3 ranks.
#include <gtest/gtest.h>

#include <cstdio>

#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/scene/silo.hpp"
#include "gransph/time/relaxation.hpp"
#include "test_support.hpp"

using namespace gransph;

namespace {

struct Relaxed {
  long iterations;
  double force_ratio;
  std::vector<double> state;
};

template <class Geo, class Kernel>
Relaxed relax_on(const Settings& s, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  Simulation<Geo, Kernel> sim(s, build_silo<Geo::dim>(s, rank), comm);
  const auto r = relax(sim, s, comm);
  return {r.iterations, r.force_ratio, test::gathered_state(sim.particles(), comm)};
}

Settings rough_silo(int dim) {
  Settings s;
  s.dim = dim;
  s.scene = "silo";
  s.spacing = dim == 2 ? 0.04 : 0.1;
  s.silo.diameter = dim == 2 ? 0.4 : 0.6;
  s.silo.height = dim == 2 ? 1.3 : 1.1;
  s.silo.fill_height = dim == 2 ? 1.2 : 1.0;
  s.silo.outlet_width = 0.2;
  s.wall = WallCondition::Coulomb;
  s.wall_friction = 0.49;
  s.write_output = false;
  s.relax.enabled = true;
  s.relax.monitor_every = 0;
  return s;
}

template <class Geo, class Kernel>
void check_invariance(const Settings& s) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Relaxed all = relax_on<Geo, Kernel>(s, MPI_COMM_WORLD);
  if (rank == 0) {
    const Relaxed one = relax_on<Geo, Kernel>(s, MPI_COMM_SELF);
    std::printf("relaxed %s silo: %ld iterations on %d ranks, %ld on 1; |F|/|mg| %.6e vs %.6e\n", Geo::name,
                all.iterations, size, one.iterations, all.force_ratio, one.force_ratio);
    EXPECT_EQ(all.iterations, one.iterations);
    EXPECT_EQ(all.force_ratio, one.force_ratio);
    EXPECT_TRUE(test::bitwise_equal(all.state, one.state)) << "on " << size << " ranks";
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace

TEST(RelaxationParallel, PlaneStrainSiloBitIdenticalAcrossRankCounts) {
  check_invariance<PlaneStrain, WendlandC2<2>>(rough_silo(2));
}

TEST(RelaxationParallel, ThreeDSiloBitIdenticalAcrossRankCounts) {
  check_invariance<ThreeD, WendlandC2<3>>(rough_silo(3));
}

// Walls that slide up during relaxation (-relax_wall_slip) with Coulomb-only wall shear: the
// slip follows the pseudo-time, the same on every rank.
TEST(RelaxationParallel, PlaneStrainSiloWithWallSlipBitIdenticalAcrossRankCounts) {
  Settings s = rough_silo(2);
  s.wall_pair_shear_free = true;
  s.relax.wall_slip = 0.25;
  check_invariance<PlaneStrain, WendlandC2<2>>(s);
}
