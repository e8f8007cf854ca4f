// PRT shading per vertex (Sloan, Kautz & Snyder 2002): the outgoing radiance of a diffuse
// surface, L_o = (rho / pi) max(0, sum_i L_i T_i), from the vertex's transfer vector T and the
// environment's (already rotated) SH coefficients L, interpolated across the triangle as the
// DirectX 9 PRT sample does.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec4 aT0; // T0..T3
layout(location = 2) in vec4 aT1; // T4..T7
layout(location = 3) in vec4 aT2; // T8..T11
layout(location = 4) in vec4 aT3; // T12..T15 (0 for an order-3 bake)

#include "common/sh.glsl"

layout(location = 0) uniform mat4 uViewProjection;
layout(location = 1) uniform vec3 uReflectance; // rho / pi per channel
layout(location = 2) uniform vec4 uLight[16];   // L_i, rgb in cd/m²

out vec3 vRadiance;

void main() {
    vRadiance = uReflectance * max(prtIrradiance(uLight, aT0, aT1, aT2, aT3), vec3(0.0f));
    gl_Position = uViewProjection * vec4(aPosition, 1.0f);
}
