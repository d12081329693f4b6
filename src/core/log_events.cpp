#include "gransph/core/log_events.hpp"

namespace gransph {

const LogEvents& log_events() {
  static const LogEvents events = [] {
    LogEvents e{};
    PetscClassId cls = 0;
    PetscClassIdRegister("gransph", &cls);
    PetscLogEventRegister("NeighbourSearch", cls, &e.neighbours);
    PetscLogEventRegister("PairsInRange", cls, &e.compact);
    PetscLogEventRegister("HaloExchange", cls, &e.halo);
    PetscLogEventRegister("Migration", cls, &e.migrate);
    PetscLogEventRegister("Rebalance", cls, &e.rebalance);
    PetscLogEventRegister("WallExtrapolate", cls, &e.walls);
    PetscLogEventRegister("RatesLoop", cls, &e.rates);
    PetscLogEventRegister("StressPlastic", cls, &e.stress);
    PetscLogEventRegister("ForceLoop", cls, &e.forces);
    PetscLogEventRegister("Integrate", cls, &e.integrate);
    PetscLogEventRegister("Output", cls, &e.io);
    return e;
  }();
  return events;
}

}  // namespace gransph
