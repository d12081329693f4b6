#pragma once
// Giving the heap's free pages back to the system (glibc; elsewhere nothing).
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace gransph {

/// Called where large temporaries were just freed: the scene's grown arrays, the half of the
/// scene the first migration sends away, the buffers of the first rebuild after a start or a
/// repartition. Their pages would otherwise stay resident for the whole run, partly reused.
/// Not after every rebuild: walking the heap then cost a rebuild-heavy run (the main job, a
/// rebuild every 8 steps of 10,000 particles) 6% of its wall time.
inline void trim_heap() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace gransph
