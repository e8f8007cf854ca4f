// Disk AO per pixel (Hoberock & Jia 2007, GPU Gems 3 ch. 12; chiaro/ao/disks.h's
// diskAoTrianglesAt is its CPU reference): every pixel of the G-buffer a receiver, at its
// world position (from the linear view depth) facing its shading normal, walks the triangle
// tree (common/disk_tree_walk.glsl): far parts are disks (the tree's parents), near parts
// the triangles themselves with their exact form factor (triangleOcclusion). No screen-space
// information is used: what is off screen or hidden behind the first surface still occludes.
//
// Passes: the vertices' passes 1 .. k − 1 ran on the CPU; their accessibility weighs the
// nodes here, (previous, last) per node, both 1 in pass 1. With k ≥ 2 the pixel's passes
// k − 1 and k come from one walk and are combined as on the CPU (diskCombine).
#include "common/disk_ao.glsl"
#include "common/lighting.glsl"
#include "common/view_position.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D uViewDepth; // −z_view, 0 where empty
layout(binding = 1) uniform sampler2D uNormal;    // view space, octahedral
layout(std430, binding = 1) readonly buffer Nodes { vec4 uNodes[]; };
layout(std430, binding = 2) readonly buffer Links { ivec2 uLinks[]; };
layout(std430, binding = 3) readonly buffer Weights { vec2 uWeights[]; }; // (previous, last)
layout(std430, binding = 4) readonly buffer Corners { vec4 uCorners[]; }; // 3 per triangle
layout(std430, binding = 5) readonly buffer Reach { float uReach[]; };  // per node
layout(r16f, binding = 0) writeonly uniform image2D uAo;
layout(rgba16f, binding = 1) writeonly uniform image2D uBent; // view space

uniform mat4 uViewToWorld;
uniform vec2 uNdcToView; // tan of the half field of view, per axis
uniform int uTerm;       // 0: the shadow term, 1: the form factor (the parents)
uniform int uPasses, uCombine;
uniform float uEpsilon, uBlendZone;
uniform float uMaxDistance; // occluders farther away cast nothing (FLT_MAX: none)
uniform float uSlack; // world units: the reconstructed position's float noise

vec3 gPosition = vec3(0.0f), gNormal = vec3(0.0f);
vec2 gOcclusion = vec2(0.0f); // (previous, last)
vec3 gAway = vec3(0.0f);      // Σ t v̂ (last): the bent normal leans away from it

void diskTreeUse(int node, int element, float share) {
    const vec4 a = uNodes[2 * node], b = uNodes[2 * node + 1];
    const vec3 v = a.xyz - gPosition;
    float t;
    if (element < 0) {
        t = uTerm == 0 ? diskShadow(v, gNormal, b.xyz, a.w) : diskFormFactor(v, gNormal, b.xyz, a.w);
    } else {
        const vec3 c0 = uCorners[3 * element].xyz, c1 = uCorners[3 * element + 1].xyz,
                   c2 = uCorners[3 * element + 2].xyz;
        const float tolerance = uSlack + 1e-3f * sqrt(a.w * 3.14159265f);
        t = triangleOcclusion(gPosition, gNormal, c0, c1, c2, b.xyz, tolerance, uMaxDistance);
    }
    if (t <= 0.0f) return;
    const vec2 w = share * uWeights[node];
    gOcclusion += w * t;
    if (dot(v, v) > 0.0f) gAway += w.y * t * normalize(v);
}

float diskTreeReach(int node, bool leaf) {
    return uReach[node];
}

#include "common/disk_tree_walk.glsl"

void main() {
    const ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    const ivec2 size = textureSize(uViewDepth, 0);
    if (q.x >= size.x || q.y >= size.y) return;
    const float depth = texelFetch(uViewDepth, q, 0).r;
    if (depth <= 0.0f) { // nothing drawn: open sky
        imageStore(uAo, q, vec4(1.0f));
        imageStore(uBent, q, vec4(0.0f));
        return;
    }
    const vec3 viewPos = viewPositionFromDepth(vec2(q) + 0.5f, vec2(size), uNdcToView, depth);
    const vec3 viewNormal = octDecode(texelFetch(uNormal, q, 0).rg);
    gPosition = (uViewToWorld * vec4(viewPos, 1.0f)).xyz;
    gNormal = normalize(mat3(uViewToWorld) * viewNormal);
    gOcclusion = vec2(0.0f);
    gAway = vec3(0.0f);
    walkDiskTree(gPosition, uEpsilon, uBlendZone, uMaxDistance);
    const vec2 a = clamp(1.0f - gOcclusion, 0.0f, 1.0f);
    const float ao = uPasses == 1 ? a.y : diskCombine(uCombine, a.x, a.y);
    imageStore(uAo, q, vec4(ao));
    const vec3 bent = gNormal - gAway;
    const vec3 bentWorld = dot(bent, bent) > 1e-12f ? normalize(bent) : gNormal;
    imageStore(uBent, q, vec4(transpose(mat3(uViewToWorld)) * bentWorld, 0.0f));
}
