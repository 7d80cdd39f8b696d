#version 460
// rc_select: cache_select.comp for radiance records (glossy scenes only; host/ic/record_kind.h):
// the same compaction, and a glossy lobe the records serve is a candidate even where it has no
// Lambertian part (a conductor's albedo in the G-buffer is 0).
#extension GL_GOOGLE_include_directive : require
#define ICVK_RC_RECORDS 1
#include "lib/cache_select.glsl"
