// tiny_gltf_impl.cpp: the one translation unit that compiles tinygltf's implementation, so that
// the sanitizer and fuzzing builds instrument it like our own code (Debian's libtinygltf.so would
// hide it from both).
#define TINYGLTF_IMPLEMENTATION
#include "scene/gltf_model.h"
