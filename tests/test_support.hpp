#pragma once
// Small scenes and helpers shared by the tests.
#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "gransph/core/settings.hpp"
#include "gransph/io/particle_output.hpp"
#include "gransph/physics/materials/drucker_prager.hpp"
#include "gransph/scene/column.hpp"
#include "gransph/time/simulation.hpp"

namespace gransph::test {

/// A column of thesis pellets (rho 2260, G 2 MPa, nu 0.4, c1 = 1.05) 0.2 m wide (and deep, in
/// 3D) and 0.5 m high between frictionless walls: the column at rest of
/// inputs/column-at-rest.yaml. Callers add damping or relaxation.
inline Settings confined_column(int dim, double spacing) {
  Settings s;
  s.dim = dim;
  s.spacing = spacing;
  s.column.length = 0.2;
  s.column.width = 0.2;
  s.column.height = 0.5;
  s.column.domain_length = 0.2;
  s.column.right_wall = true;
  s.wall = WallCondition::FreeSlip;
  s.write_output = false;
  return s;
}

/// A closed cylindrical silo of thesis pellets (3D scene; flat bottom, the gate never opens),
/// diameter D, wall height, fill height and spacing as given. Callers add walls, damping or
/// relaxation, and pick the model.
inline Settings closed_cylinder(double diameter, double height, double fill_height, double spacing) {
  Settings s;
  s.dim = 3;
  s.scene = "silo";
  s.spacing = spacing;
  s.silo.diameter = diameter;
  s.silo.height = height;
  s.silo.fill_height = fill_height;
  s.silo.open_time = 1e9;  // stays closed
  s.write_output = false;
  return s;
}

/// The Bui et al. (2008) aluminium-rod column of inputs/column-bui2008.opts (plane strain,
/// 0.2 m x 0.1 m, no-slip floor and wall, geostatic start).
inline Settings bui_column(double spacing) {
  Settings s;
  s.dim = 2;
  s.spacing = spacing;
  s.column.length = 0.2;
  s.column.height = 0.1;
  s.column.domain_length = 0.6;
  s.material.density = 2650.0;
  s.material.shear_modulus = 323077.0;
  s.material.poisson_ratio = 0.3;
  double c1 = 0.0, c2 = 0.0;
  drucker_prager_from_mohr_coulomb(19.8, 0.0, DruckerPragerFit::PlaneStrain, c1, c2);
  set_drucker_prager(s.material, c1, c2);
  s.wall = WallCondition::NoSlip;
  s.geostatic = true;
  s.write_output = false;
  return s;
}

/// A free-standing cylinder of the dry sand of inputs/column-cylinder-sand.opts (r0 = 0.1 m,
/// rho 1500, E = 1 MPa, nu = 0.3, phi = 30 deg fitted to compression, no-slip floor, geostatic
/// start, alpha = 0.1), H0 = a r0, for the model given.
inline Settings sand_cylinder(Model model, double aspect, double spacing, double floor_radius) {
  Settings s;
  s.dim = 3;
  s.model = model;
  s.spacing = spacing;
  s.column.shape = ColumnShape::Cylinder;
  s.column.radius = 0.1;
  s.column.height = aspect * 0.1;
  s.column.domain_radius = floor_radius;
  s.material.density = 1500.0;
  s.material.shear_modulus = 384615.0;
  s.material.poisson_ratio = 0.3;
  double c1 = 0.0, c2 = 0.0;
  drucker_prager_from_mohr_coulomb(30.0, 0.0, DruckerPragerFit::Compression, c1, c2);
  set_drucker_prager(s.material, c1, c2);
  s.wall = WallCondition::NoSlip;
  s.geostatic = true;
  s.viscosity_alpha = 0.1;
  s.write_output = false;
  return s;
}

/// A small collapse of the Bui column's material, quick enough for unit tests.
inline Settings small_column(int dim = 2) {
  Settings s = bui_column(dim == 2 ? 0.005 : 0.01);
  s.dim = dim;
  s.column.length = 0.1;
  s.column.height = 0.05;
  s.column.width = 0.04;
  s.column.domain_length = 0.3;
  if (dim == 3) {  // enough material that every rank of a 4-way split owns some
    s.column.height = 0.08;
    s.column.width = 0.06;
    s.column.domain_length = 0.16;
  }
  return s;
}

/// The chute of inputs/chute-bagnold.opts: a mu(I) layer of glass beads (d = 5 mm) 5 cm deep on
/// a rough floor at 25 degrees, periodic along the slope, at `spacing`.
inline Settings bagnold_chute(int dim, double spacing) {
  Settings s;
  s.dim = dim;
  s.scene = "chute";
  s.spacing = spacing;
  s.chute.angle = 25.0;
  s.chute.depth = 0.05;
  s.chute.length = 0.05;
  s.chute.width = 0.04;  // 3D: a period must hold two list radii (about 6 dx)
  s.material.model = "mu_i";
  s.material.density = 1470.0;
  s.material.shear_modulus = 2e5;
  s.material.poisson_ratio = 0.3;
  s.material.law.set("mui_grain_diameter", 0.005);
  s.geostatic = true;
  s.wall = WallCondition::NoSlip;
  s.viscosity_alpha = 0.1;
  s.viscosity_hourglass = 0.2;
  s.write_output = false;
  return s;
}

/// The raw state of all owned particles (gid, x, v, rho, stress, plastic strain) in global-id
/// order, gathered on rank 0 (empty elsewhere).
template <int D>
std::vector<double> gathered_state(const ParticleSet<D>& ps, MPI_Comm comm) {
  constexpr int cols = 1 + 2 * D + 1 + 6 + 1 + 2;
  std::vector<double> mine;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    mine.push_back(static_cast<double>(ps.gid[i]));
    for (int d = 0; d < D; ++d) mine.push_back(ps.x[d][i]);
    for (int d = 0; d < D; ++d) mine.push_back(ps.v[d][i]);
    mine.push_back(ps.rho[i]);
    for (int c = 0; c < 6; ++c) mine.push_back(ps.s[c][i]);
    mine.push_back(ps.plastic_strain[i]);
    mine.push_back(ps.mass[i]);
    mine.push_back(static_cast<double>(ps.level[i]));
  }
  std::vector<double> flat;
  for (const auto& r : gather_rows(mine, cols, comm)) flat.insert(flat.end(), r.begin(), r.end());
  return flat;
}

inline bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace gransph::test
