// Compiles the shared traversal once in C++ so its errors show in core builds.
#include "accel/cpu_trace.h"
