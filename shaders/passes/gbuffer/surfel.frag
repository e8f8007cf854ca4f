// Surfel splatting, per pixel: the view ray's hit with the disk (common/surfel.glsl), its
// depth written exactly; its kernel at the smaller of the hit's distance and the pixel's from
// the projected centre (the low-pass filter). CHIARO_SURFEL_VISIBILITY: depth only, pushed back by the blending
// band; otherwise the kernel-weighted attributes, added up (blending ONE, ONE) by every splat
// whose hit lies in front of that depth.
#include "common/surfel.glsl"

in vec3 vViewPosition;
flat in vec3 vCentre;
flat in vec3 vNormal;
flat in float vRadius;
flat in vec3 vAlbedo;
flat in vec2 vCentrePixel;

uniform mat4 uProjection;

#ifndef CHIARO_SURFEL_VISIBILITY
layout(location = 0) out vec4 oNormalWeight; // view-space normal · w, w
layout(location = 1) out vec4 oAlbedoDepth;  // albedo · w, view depth · w
#endif

void main() {
    vec3 dir = normalize(vViewPosition);
    vec2 hit = surfelRayHit(dir, vCentre, vNormal, vRadius);
    float d2 = surfelDistance2(hit.y, gl_FragCoord.xy, vCentrePixel);
    if (hit.x <= 0.0f || d2 > 1.0f) discard;
    vec3 p = dir * hit.x;
#ifdef CHIARO_SURFEL_VISIBILITY
    p += dir * (kSurfelDepthBand * vRadius);
#endif
    vec4 clip = uProjection * vec4(p, 1.0f);
    gl_FragDepth = 0.5f * clip.z / clip.w + 0.5f;
#ifndef CHIARO_SURFEL_VISIBILITY
    float w = surfelWeight(d2);
    vec3 n = dot(vNormal, dir) > 0.0f ? -vNormal : vNormal; // two-sided, as the meshes
    oNormalWeight = vec4(n * w, w);
    oAlbedoDepth = vec4(vAlbedo * w, -p.z * w);
#endif
}
