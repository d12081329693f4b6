// gransph: SPH granular flow. Reads options (PETSc database, -options_file), runs, reports.
#include <petscsys.h>

#include <cstdio>
#include <string>

#include "gransph/core/error.hpp"
#include "gransph/core/settings.hpp"
#include "gransph/physics/material.hpp"
#include "gransph/scene/model.hpp"
#include "gransph/app/run.hpp"

static const char help[] =
    "gransph: SPH simulation of granular flow (elastic-plastic continuum, Drucker-Prager).\n"
    "Usage: mpirun -n 2 gransph -options_file inputs/column-bui2008.opts [options]\n";

// PETSc reads -options_file inside PetscInitialize and answers a missing file with a long
// trace; check the files first (and the files they name in turn, as PETSc reads them: relative
// to the working directory) so the user gets one line naming the file.
static bool options_file_readable(const std::string& opt, const std::string& path, const std::string& named_in,
                                  int depth) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) {
    std::fprintf(stderr, "gransph: error: option %s%s: cannot read file '%s'\n", opt.c_str(),
                 named_in.empty() ? "" : (" in '" + named_in + "'").c_str(), path.c_str());
    return false;
  }
  bool ok = true;
  if (opt == "-options_file" && depth < 8) {
    char line[4096];
    while (ok && std::fgets(line, sizeof line, f)) {
      char name[64], value[4000];
      if (std::sscanf(line, " %63s %3999s", name, value) == 2 && std::string(name) == "-options_file")
        ok = options_file_readable(name, value, path, depth + 1);
    }
  }
  std::fclose(f);
  return ok;
}

static bool options_files_readable(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    const std::string opt = argv[i];
    if (opt != "-options_file" && opt != "-options_file_yaml") continue;
    if (!options_file_readable(opt, argv[i + 1], "", 0)) return false;
  }
  return true;
}

int main(int argc, char** argv) {
  if (!options_files_readable(argc, argv)) return 2;
  if (PetscInitialize(&argc, &argv, nullptr, help)) return 1;
  int status = 0;
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  try {
    const gransph::Settings settings = gransph::read_settings({gransph::material_options(), gransph::model_check()});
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
