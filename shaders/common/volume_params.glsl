// The volume pass's parameter block (shaders/passes/volume/volume_march.comp), shared with its
// C++ side (chiaro/render/passes/volume/volume_pass.h) and the CPU reference
// (chiaro/volume/dvr_reference.h): one std140 uniform buffer, VolumeBlock { VolumeParams
// uVolume; }. mat4s first, then vec4s, then scalars: the C++ mirror has std140's offsets (a
// test asks the driver).
#ifndef CHIARO_VOLUME_PARAMS_GLSL
#define CHIARO_VOLUME_PARAMS_GLSL

struct VolumeParams {
    mat4 worldToIndex;       // world -> voxel index (sample centres at integers)
    mat4 indexToWorld;       // its inverse
    mat4 gradientToWorld;    // index-space gradient -> world-space gradient (inverse transpose)
    mat4 viewToWorld;        // the camera
    mat4 invProjection;      // clip -> view space of the padded camera
    vec4 toSun;              // xyz: towards the sun (world); w: 1 when there is one
    vec4 sunIlluminance;     // rgb: the sun's illuminance at normal incidence, lux
    vec4 ambient;            // rgb: the sky's ambient radiance, cd/m²
    vec4 size;               // xyz: samples along each axis; w: unused
    ivec4 bricks;            // xyz: the occupancy grid's bricks; w: cells a brick (0: no skipping)
    vec4 lightSize;          // xyz: the light volume's samples (uLight); w: unused
    float step;              // the march's step, world units
    float transferLo;        // the transfer function's first value
    float transferScale;     // 1 / its value span
    float transferEntries;   // its table's texels
    float surfaceGradient;   // dvrSurfaceWeight's gradient of a surface, value units / world unit
    float terminate;         // the march ends where the transmittance falls below this
    int maxSteps;            // at most this many steps a ray
    int jitter;              // 1: each ray starts at a per-pixel fraction of a step
    ivec2 guard;             // the frame's guard band, pixels (the output covers the padded frame)
    int frame;               // the frame's index (the jitter's sequence)
    int shading;             // 1: gradient shading; 0: emission only (albedo · ambient, no sun)
    int preintegrate;        // 1: pre-integrated segments (uIntegral); 0: one sample a step
    float transferRows;      // its table's rows over |∇v| (1: a one-dimensional function)
    float gradientScale;     // 1 / the |∇v| of its last row, per world unit of the scene
    int lightVolume;         // 1: the sun and the sky through uLight (shadow, local AO)
    float shadowStep;        // the light volume's steps towards the sun, world units
    float aoRadius;          // its local ambient occlusion's radius, world units
    int aoSteps;             // steps along each of its 14 directions
};

#endif
