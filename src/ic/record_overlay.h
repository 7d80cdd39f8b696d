// record_overlay.h: the record overlay AOV: the image with every record's centre (a dot) and
// footprint drawn over it, coloured by coarse-to-fine level, so one can see where the build put its
// records and how far each reaches. The footprint is the world-space boundary the weights reach, a
// circle of radius a R_i (split sphere) or the ellipse of semi-axes a R_u, a R_v along the record's
// axes (Hessian records), in its tangent plane, projected through the camera.
#pragma once
#include <cstdint>
#include <vector>

#include "shared/types.h"

namespace icvk {

std::vector<float> record_overlay(const std::vector<float>& rgb, const gpu::FrameUniforms& frame, float accuracy,
                                  const std::vector<gpu::IcRecord>& records);

}  // namespace icvk
