#pragma once
// The geometry x kernel combinations the engine is compiled for; each file of Simulation's
// member functions instantiates them.
#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/kernels.hpp"

#define GRANSPH_INSTANTIATE_SIMULATION                             \
  template class Simulation<PlaneStrain, WendlandC2<2>>;           \
  template class Simulation<PlaneStrain, CubicSpline<2>>;          \
  template class Simulation<PlaneStrain, QuinticSpline<2>>;        \
  template class Simulation<ThreeD, WendlandC2<3>>;                \
  template class Simulation<ThreeD, CubicSpline<3>>;               \
  template class Simulation<ThreeD, QuinticSpline<3>>;             \
  template class Simulation<Axisymmetric, WendlandC2<2>>;          \
  template class Simulation<Axisymmetric, CubicSpline<2>>;         \
  template class Simulation<Axisymmetric, QuinticSpline<2>>;
