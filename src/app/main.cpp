// gransph: SPH granular flow. Reads options (PETSc database, -options_file), runs, reports.
#include <petscsys.h>

#include <cstdio>
#include <string>

#include "gransph/core/error.hpp"
#include "gransph/core/settings.hpp"
#include "gransph/core/version.hpp"
#include "gransph/physics/material.hpp"
#include "gransph/physics/wall_conditions.hpp"
#include "gransph/scene/model.hpp"
#include "gransph/app/command_line.hpp"
#include "gransph/app/run.hpp"

static const char help[] =
    "gransph: SPH simulation of granular flow (elastic-plastic continuum, Drucker-Prager).\n"
    "Usage: mpirun -n 2 gransph -options_file inputs/column-bui2008.opts [options]\n";

int main(int argc, char** argv) {
  // -version: this build, before PETSc (whose own -version prints PETSc's).
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "-version") {
      std::printf("gransph %s (%s)\n", GRANSPH_VERSION, gransph::git_describe());
      return 0;
    }
  if (!gransph::check_command_line(argc, argv)) return 2;
  if (PetscInitialize(&argc, &argv, nullptr, help)) return 1;
  int status = 0;
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  try {
    const gransph::Settings settings = gransph::read_settings(
        {gransph::material_options(), gransph::wall_options(), gransph::model_check()});
    PetscBool help_requested = PETSC_FALSE;
    PetscOptionsHasName(nullptr, nullptr, "-help", &help_requested);
    if (!help_requested) gransph::run_simulation(settings, PETSC_COMM_WORLD);
  } catch (const gransph::InputError& e) {
    if (rank == 0) std::fprintf(stderr, "gransph: error: %s\n", e.what());
    status = 2;
  } catch (const std::exception& e) {
    if (rank == 0) std::fprintf(stderr, "gransph: run failed: %s\n", e.what());
    status = 3;
  }
  PetscFinalize();
  return status;
}
