// record_overlay.h: the record overlay AOV: the image with every record's centre (a dot) and
// footprint (a circle of radius a R_i, projected at the record's depth) drawn over it, coloured by
// coarse-to-fine level, so one can see where the build put its records and how far each reaches.
#pragma once
#include <cstdint>
#include <vector>

#include "shared/types.h"

namespace icvk {

std::vector<float> record_overlay(const std::vector<float>& rgb, uint32_t width, uint32_t height, float accuracy,
                                  const std::vector<gpu::IcRecord>& records);

}  // namespace icvk
