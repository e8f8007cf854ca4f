// G-buffer geometry pass: world-space vertices to clip space; normals to view space.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;

#include "common/gbuffer_params.glsl"

layout(std140, binding = 0) uniform GBufferDrawBlock { GBufferDraw uDraw; };
// Object-space light per vertex (VertexAoPass: the disks), of every draw's vertices one after
// another: (AO, indirect irradiance in lux RGB); read only when uDraw.vertexAoOffset >= 0.
// gl_VertexID is the index drawn.
// (Declared only when the pass reads it: a vertex-shader storage buffer is optional in GL.)
#ifdef CHIARO_VERTEX_AO
layout(std430, binding = 0) readonly buffer VertexAoBuffer { vec4 vertexAo[]; };
#endif

out vec3 vNormal;
out float vVertexAo;
out vec3 vIndirect; // lux
out vec3 vViewPosition;
out vec2 vUv;

void main() {
    vNormal = mat3(uDraw.normalToView) * aNormal;
    // chiaro's meshes keep UVs with the origin at the bottom-left; glTF images have row 0 at
    // the top and were uploaded that way, so they are sampled at t = 1 - v.
    vUv = vec2(aUv.x, 1.0f - aUv.y);
    vec4 light = vec4(1.0f, 0.0f, 0.0f, 0.0f);
#ifdef CHIARO_VERTEX_AO
    if (uDraw.vertexAoOffset >= 0) light = vertexAo[uDraw.vertexAoOffset + gl_VertexID];
#endif
    vVertexAo = light.x;
    vIndirect = light.yzw;
    vec4 view = uDraw.modelView * vec4(aPosition, 1.0f);
    vViewPosition = view.xyz;
    gl_Position = uDraw.projection * view;
}
