// fault.h: fault injection for the reliability tests (docs/reliability.md). Nothing happens unless
// the environment asks for it:
//   ICVK_FAULT_INTERRUPT=PHASE[:N]   raise SIGINT, as a Ctrl-C would, when the N-th PHASE begins
//                                    (N defaults to 1)
// The phases, in a render's order: load (the scene file), bvh (the scene tables), direct (the
// direct pass of --method ic), level (each cache level), splat, write (the outputs). The Ctrl-C at
// "every phase" of the issue is then a loop over these names instead of a race against a timer.
#pragma once

namespace icvk {

// Marks the start of `phase`; raises SIGINT there if ICVK_FAULT_INTERRUPT names it.
void fault_phase(const char* phase);

}  // namespace icvk
