// Compiles every shared header once inside the core library, under the core's strict float
// warnings (-Wdouble-promotion, -Wfloat-conversion), so a double creeping into shared GPU code
// fails the build even before any CPU reference calls it.
#include "shared/frame.h"
#include "shared/hsh.h"
#include "shared/layout.h"
#include "shared/prelude.h"
#include "shared/rc_frames.h"
#include "shared/rc_layout.h"
#include "shared/rng.h"
#include "shared/sampling.h"
#include "shared/trig.h"
#include "shared/types.h"
