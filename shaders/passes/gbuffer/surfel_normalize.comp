// Surfel splatting, last step: where splats were accumulated, the weighted sums divided by
// the summed weight become the G-buffer's pixel (the normal renormalised and octahedrally
// encoded; the albedo; a diffuse material; the view depth). Pixels without splats, or where
// a mesh lies in front (its depth failed their test), keep what the meshes wrote.
#include "common/lighting.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D uNormalWeight;
layout(binding = 1) uniform sampler2D uAlbedoDepth;
layout(rg16_snorm, binding = 0) uniform writeonly image2D uNormal;
layout(rgba16f, binding = 1) uniform writeonly image2D uBaseColor;
layout(rgba8, binding = 2) uniform writeonly image2D uMaterial;
layout(rgba16f, binding = 3) uniform writeonly image2D uEmissive;
layout(r32f, binding = 4) uniform writeonly image2D uViewDepth;

uniform vec4 uMaterialParams; // metallic, roughness, specular, shading model / 255

void main() {
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(g, imageSize(uNormal)))) return;
    vec4 nw = texelFetch(uNormalWeight, g, 0);
    if (nw.w <= 0.0f) return;
    vec4 ad = texelFetch(uAlbedoDepth, g, 0) / nw.w;
    vec3 n = length(nw.xyz) > 0.0f ? normalize(nw.xyz) : vec3(0, 0, 1);
    imageStore(uNormal, g, vec4(octEncode(n), 0.0f, 0.0f));
    imageStore(uBaseColor, g, vec4(ad.rgb, 1.0f));
    imageStore(uMaterial, g, uMaterialParams);
    imageStore(uEmissive, g, vec4(0.0f, 0.0f, 0.0f, 1.0f));
    imageStore(uViewDepth, g, vec4(ad.a, 0.0f, 0.0f, 0.0f));
}
