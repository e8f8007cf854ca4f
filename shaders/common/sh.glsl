// Real spherical harmonics up to order 4 (bands l = 0..3, sixteen coefficients), for
// precomputed radiance transfer (Sloan, Kautz & Snyder 2002). The first nine functions are
// common/sh9.glsl's, in its order and on its axes; band 3 follows in the same (l, m) order,
// m = -3 .. 3, on the world's unit direction (x, y, z) as sh9.glsl uses it:
//   0.590044 y (3x² - y²), 2.890611 xyz, 0.457046 y (5z² - 1), 0.373176 z (5z² - 3),
//   0.457046 x (5z² - 1), 1.445306 z (x² - y²), 0.590044 x (x² - 3y²)
// (the constants sqrt(35/32π), sqrt(105/4π), sqrt(21/32π), sqrt(7/16π), sqrt(105/16π)).
// Orthonormal over the sphere: ∫ Y_i Y_j dω = δ_ij.
#ifndef CHIARO_SH_GLSL
#define CHIARO_SH_GLSL

#include "common/sh9.glsl"

struct Sh16Basis {
    vec4 a; // Y0 .. Y3
    vec4 b; // Y4 .. Y7
    vec4 c; // Y8 .. Y11
    vec4 d; // Y12 .. Y15
};

CHIARO_FN Sh16Basis sh16Basis(vec3 v) {
    Sh9Basis low = sh9Basis(v);
    Sh16Basis s;
    s.a = low.a;
    s.b = low.b;
    const float x = v.x, y = v.y, z = v.z, z2 = z * z;
    s.c = vec4(low.c, 0.590044f * y * (3.0f * x * x - y * y), 2.890611f * x * y * z,
               0.457046f * y * (5.0f * z2 - 1.0f));
    s.d = vec4(0.373176f * z * (5.0f * z2 - 3.0f), 0.457046f * x * (5.0f * z2 - 1.0f),
               1.445306f * z * (x * x - y * y), 0.590044f * x * (x * x - 3.0f * y * y));
    return s;
}

// The irradiance PRT gives at a vertex: E = Σ_i L_i T_i, with L_i the environment's
// radiance coefficients (rgb, cd/m²; unused entries 0) and T_i the vertex's scalar diffuse
// transfer (t0..t3 hold T0..T15; an order-3 bake leaves T9..T15 at 0). Lux for cd/m².
// No clamp: a transfer vector of a shadowed point is band-limited, and a negative E is
// the ringing the caller decides about (the PRT pass clamps at 0, as sh9Irradiance).
CHIARO_FN vec3 prtIrradiance(vec4 l[16], vec4 t0, vec4 t1, vec4 t2, vec4 t3) {
    vec3 e = vec3(l[0]) * t0.x + vec3(l[1]) * t0.y + vec3(l[2]) * t0.z + vec3(l[3]) * t0.w;
    e += vec3(l[4]) * t1.x + vec3(l[5]) * t1.y + vec3(l[6]) * t1.z + vec3(l[7]) * t1.w;
    e += vec3(l[8]) * t2.x + vec3(l[9]) * t2.y + vec3(l[10]) * t2.z + vec3(l[11]) * t2.w;
    e += vec3(l[12]) * t3.x + vec3(l[13]) * t3.y + vec3(l[14]) * t3.z + vec3(l[15]) * t3.w;
    return e;
}

#endif
