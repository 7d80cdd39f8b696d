// hash.h: FNV-1a 64, the one hash icvk keys files and caches with, and byte-order-fixed helpers so
// a hash of numbers is the same on every machine.
#pragma once
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

namespace icvk {

// The 64-bit FNV offset basis (0xcbf29ce484222325). Until cache file format 4 it lacked its last
// digit, so the files' checksums and scene hashes were not the FNV-1a 64 docs/cache-file.md names.
constexpr uint64_t k_fnv1a_basis = 14695981039346656037ull;
static_assert(k_fnv1a_basis == 0xcbf29ce484222325ull, "the FNV-1a 64 offset basis");

// FNV-1a over bytes, chained through `h`.
uint64_t fnv1a(const void* data, size_t size, uint64_t h = k_fnv1a_basis);
// `v`'s four bytes little-endian; a vec3 as three floats' bit patterns.
uint64_t hash_u32(uint32_t v, uint64_t h);
uint64_t hash_vec3(const glm::vec3& v, uint64_t h);

}  // namespace icvk
