// PRT shading per texel (Sloan, Kautz & Snyder 2002, at AO-map resolution): the transfer
// vector T0..T15 from the four layers of the maps at the pixel's UV, then the outgoing
// radiance L_o = (rho / pi) max(0, sum_i L_i T_i) as prt.vert's per vertex.
#include "common/sh.glsl"

in vec2 vUv;
layout(location = 1) uniform vec3 uReflectance; // rho / pi per channel
layout(location = 2) uniform vec4 uLight[16];   // L_i, rgb in cd/m²
layout(binding = 0) uniform sampler2DArray uTransfer; // layer k: T4k..T4k+3

layout(location = 0) out vec4 oColor;

void main() {
    vec4 t0 = texture(uTransfer, vec3(vUv, 0.0f)), t1 = texture(uTransfer, vec3(vUv, 1.0f));
    vec4 t2 = texture(uTransfer, vec3(vUv, 2.0f)), t3 = texture(uTransfer, vec3(vUv, 3.0f));
    oColor = vec4(uReflectance * max(prtIrradiance(uLight, t0, t1, t2, t3), vec3(0.0f)), 1.0f);
}
