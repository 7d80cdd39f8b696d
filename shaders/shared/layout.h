// layout.h: specialization-constant ids, descriptor bindings and workgroup sizes shared by the
// host and the kernels. Kernels never hard-code their workgroup size: it is specialization
// constant ICVK_SPEC_LOCAL_SIZE_X, set by the host when the pipeline is created.
#ifndef ICVK_SHARED_LAYOUT_H
#define ICVK_SHARED_LAYOUT_H

// Specialization constant ids (0..15 are reserved for the framework).
#define ICVK_SPEC_LOCAL_SIZE_X 0

// Default 1D workgroup size the host specializes kernels with.
#define ICVK_DEFAULT_LOCAL_SIZE_X 64

// Unit-dispatch test kernels (shaders/tests/): binding 0 is the input, binding 1 the output.
#define ICVK_BINDING_TEST_INPUT 0
#define ICVK_BINDING_TEST_OUTPUT 1

#endif
