// Spherical harmonics up to l = 2 (nine coefficients) for irradiance environment maps
// (Ramamoorthi & Hanrahan 2001, "An Efficient Representation for Irradiance Environment
// Maps"), shared by the CPU projection (chiaro/env/sh9.h) and the lighting pass.
// The real basis, in the order (l, m) = (0,0) (1,-1) (1,0) (1,1) (2,-2) (2,-1) (2,0) (2,1)
// (2,2), over unit directions (x, y, z) of the world's axes (+Y up):
//   0.282095;  0.488603 y, 0.488603 z, 0.488603 x;
//   1.092548 xy, 1.092548 yz, 0.315392 (3z² - 1), 1.092548 xz, 0.546274 (x² - y²).
#ifndef CHIARO_SH9_GLSL
#define CHIARO_SH9_GLSL

struct Sh9Basis {
    vec4 a; // Y0 .. Y3
    vec4 b; // Y4 .. Y7
    float c; // Y8
};

CHIARO_FN Sh9Basis sh9Basis(vec3 d) {
    Sh9Basis s;
    s.a = vec4(0.282095f, 0.488603f * d.y, 0.488603f * d.z, 0.488603f * d.x);
    s.b = vec4(1.092548f * d.x * d.y, 1.092548f * d.y * d.z, 0.315392f * (3.0f * d.z * d.z - 1.0f),
               1.092548f * d.x * d.z);
    s.c = 0.546274f * (d.x * d.x - d.y * d.y);
    return s;
}

// Irradiance E(n) = sum_lm A_l L_lm Y_lm(n) with the cosine lobe's zonal factors
// A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4. `e` holds A_l L_lm per coefficient (rgb), as
// chiaro::env::Sh9::irradianceCoefficients() gives them: E in lux for L in cd/m².
CHIARO_FN vec3 sh9Irradiance(vec4 e[9], vec3 n) {
    Sh9Basis y = sh9Basis(n);
    vec3 r = vec3(e[0]) * y.a.x + vec3(e[1]) * y.a.y + vec3(e[2]) * y.a.z + vec3(e[3]) * y.a.w +
             vec3(e[4]) * y.b.x + vec3(e[5]) * y.b.y + vec3(e[6]) * y.b.z + vec3(e[7]) * y.b.w +
             vec3(e[8]) * y.c;
    return max(r, vec3(0.0f, 0.0f, 0.0f)); // l <= 2 rings slightly negative behind a sun
}

#endif
