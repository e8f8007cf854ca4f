#pragma once
// A volume placed in a scene for direct volume rendering (render/passes/volume/): the
// samples, the transfer function (absolute values), the scale from the volume's world units
// to the scene's (mm → m: 0.001), and the march's settings.
#include "chiaro/volume/transfer_function.h"
#include "chiaro/volume/volume.h"

namespace chiaro {

struct VolumeRenderSettings {
    float step = 0;           ///< the march's step in scene units; 0: half the finest spacing
    float terminate = 0.005f; ///< the ray ends where the transmittance falls below this
    int maxSteps = 4096;
    bool jitter = true;  ///< each ray starts at a per-pixel fraction of a step
    bool shading = true; ///< gradient shading by the sun and the sky; false: albedo × ambient
    /// Pre-integrated segments (dvrPreintegrated): a thin peak of the transfer function
    /// between two samples is still crossed, so coarse steps show no slabs; false: one
    /// sample a step, from a jittered start.
    bool preintegrate = true;
    /// Empty-space skipping: the volume cut into bricks of this many cells a side, each
    /// marked empty where the transfer function gives no extinction between its samples'
    /// minimum and maximum; rays jump over empty bricks. 0: no skipping.
    int brickSize = 8;
    /// Volumetric shadows and local ambient occlusion (Hernell, Ljung & Ynnerman 2010): a
    /// light volume of the sun's transmittance towards each point and the mean transmittance
    /// over 14 directions out to `aoRadius`, computed once on the GPU and read by the march.
    bool shadows = true;
    bool ambientOcclusion = true;
    float aoRadius = 0;       ///< scene units; 0: 12 of the finest voxel spacings
    int lightResolution = 96; ///< the light volume's samples along its longest side
    /// The gradient (value units per scene unit) at which a sample shades fully like a
    /// surface (dvrSurfaceWeight); 0: the transfer function's span over 16 voxels.
    float surfaceGradient = 0;
    int transferEntries = 1024;
    /// Throws ParameterError ("step", "terminate", "max steps", "surface gradient").
    void validate() const;
};

struct VolumeScene {
    Volume volume;
    TransferFunction transfer; ///< with absolute values (TransferFunction::resolved)
    float worldScale = 1.0f;   ///< scene units per volume world unit
    VolumeRenderSettings settings;
};

} // namespace chiaro
