# Compile flags for project code only: imported (third-party) targets are SYSTEM includes, so
# -Werror never trips on headers we do not own.
function(icvk_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                                           -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough
                                           # `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` zero-fills the rest by
                                           # design; this warning would flag every Vulkan struct.
                                           -Wno-missing-field-initializers
                                           # CPU references stay bit-reproducible: no fused multiply-adds
                                           # unless a formula asks for fma() itself.
                                           -ffp-contract=off)
  if(ICVK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Stricter float checks for the libraries (core, host), which compile every shared header: shared
# GPU code must compute in float on the CPU exactly as on the GPU, never silently in double.
# (Tests compute their references in double on purpose, so they do not get these.)
function(icvk_float_checks target)
  target_compile_options(${target} PRIVATE -Wdouble-promotion -Wfloat-conversion)
endfunction()
