# Warning flags for project code only: imported (third-party) targets are SYSTEM includes,
# so -Werror never trips on headers we do not own.
function(icvk_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null
                                           -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                                           -Woverloaded-virtual -Wimplicit-fallthrough
                                           # `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` zero-fills the rest by
                                           # design; this warning would flag every Vulkan struct.
                                           -Wno-missing-field-initializers)
  if(ICVK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
