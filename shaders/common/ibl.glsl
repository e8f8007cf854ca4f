// Image-based lighting shared by the CPU reference (chiaro/env) and the GPU passes
// (passes/environment, passes/lighting): the environment's two layouts, GGX importance
// sampling, the prefiltered mip chain's filtered importance sampling, and the split-sum
// DFG terms with multiple-scattering compensation. It follows lighting.glsl's GGX
// conventions (alpha = roughness², Smith height-correlated). Directions are world (or
// environment) space with +Y up.
#ifndef CHIARO_IBL_GLSL
#define CHIARO_IBL_GLSL

#include "common/lighting.glsl"

// Equirectangular (latitude-longitude) layout: u in [0, 1) is the azimuth phi = pi (2u - 1),
// v in [0, 1] the polar angle theta = pi v from +Y, so the top row is the zenith and the
// image's centre looks along -Z (an OpenGL camera's forward), +X to its right.
CHIARO_FN vec3 equirectDirection(vec2 uv) {
    float phi = kPi * (2.0f * uv.x - 1.0f);
    float theta = kPi * uv.y;
    float s = sin(theta);
    return vec3(s * sin(phi), cos(theta), -s * cos(phi));
}
CHIARO_FN vec2 equirectUv(vec3 d) {
    float phi = atan(d.x, -d.z);
    float theta = acos(clamp(d.y, -1.0f, 1.0f));
    return vec2(0.5f + phi / (2.0f * kPi), theta / kPi);
}

// Cube faces in GL's order (+X, -X, +Y, -Y, +Z, -Z) and GL's convention (OpenGL 4.5,
// table 8.19): (s, t) in [-1, 1]^2 with t growing along the face's rows in memory. Returns
// the direction through that point of the face, not normalised.
CHIARO_FN vec3 cubeDirection(int face, vec2 st) {
    if (face == 0) return vec3(1.0f, -st.y, -st.x);
    if (face == 1) return vec3(-1.0f, -st.y, st.x);
    if (face == 2) return vec3(st.x, 1.0f, st.y);
    if (face == 3) return vec3(st.x, -1.0f, -st.y);
    if (face == 4) return vec3(st.x, -st.y, 1.0f);
    return vec3(-st.x, -st.y, -1.0f);
}

// The solid angle of the face region [0, x] x [0, y] seen from the cube's centre (the
// integral of the area element (1 + x² + y²)^(-3/2)): a texel's exact solid angle is four
// of these (Driscoll's formula, as in AMD CubeMapGen).
CHIARO_FN float cubeAreaElement(float x, float y) {
    return atan(x * y, sqrt(x * x + y * y + 1.0f));
}
CHIARO_FN float cubeTexelSolidAngle(vec2 st0, vec2 st1) {
    return cubeAreaElement(st0.x, st0.y) - cubeAreaElement(st0.x, st1.y) -
           cubeAreaElement(st1.x, st0.y) + cubeAreaElement(st1.x, st1.y);
}

// A tangent frame around unit n (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited"): t, b, n right-handed.
CHIARO_FN mat3 tangentFrame(vec3 n) {
    float s = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (s + n.z);
    float b = n.x * n.y * a;
    return mat3(vec3(1.0f + s * n.x * n.x * a, s * b, -s * n.x), vec3(b, s + n.y * n.y * a, -n.y),
                n);
}

// The GGX normal distribution D(h) for alpha = roughness², and a half vector drawn in the
// tangent frame with density D(h) (h.n), from uniform u in [0, 1)^2 (Walter et al. 2007).
CHIARO_FN float ggxDistribution(float nh, float alpha) {
    float a2 = alpha * alpha;
    float d = nh * nh * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * d * d);
}
CHIARO_FN vec3 ggxSampleHalfVector(vec2 u, float alpha) {
    float phi = 2.0f * kPi * u.x;
    float cosTheta = sqrt((1.0f - u.y) / (1.0f + (alpha * alpha - 1.0f) * u.y));
    float sinTheta = sqrt(max(1.0f - cosTheta * cosTheta, 0.0f));
    return vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta);
}

// Smith's height-correlated visibility V = G / (4 n.l n.v), as ggxSpecular uses it.
CHIARO_FN float smithVisibility(float nv, float nl, float alpha) {
    float a2 = alpha * alpha;
    float gv = nl * sqrt(nv * nv * (1.0f - a2) + a2);
    float gl = nv * sqrt(nl * nl * (1.0f - a2) + a2);
    return 0.5f / max(gv + gl, 1e-7f);
}

// The roughness of level `level` of a prefiltered chain of `levels` levels (level 0 is the
// mirror, the last roughness 1), and the inverse for a lookup: linear in the perceptual
// roughness, as Filament's cmgen spreads them.
CHIARO_FN float prefilterRoughness(float level, float levels) {
    return levels > 1.0f ? level / (levels - 1.0f) : 0.0f;
}
CHIARO_FN float prefilterLevel(float roughness, float levels) {
    return clamp(roughness, 0.0f, 1.0f) * (levels - 1.0f);
}

// Filtered importance sampling (Krivanek & Colbert 2008): a sample drawn with density
// `pdf` (per steradian) stands for a solid angle 1 / (count pdf); reading the source at the
// MIP level whose texels have that solid angle (texel0: a level-0 texel's) removes the
// fireflies that a few hundred point samples of a sharp environment would leave.
CHIARO_FN float filteredSampleLod(float pdf, float count, float texel0) {
    float omegaS = 1.0f / (count * max(pdf, 1e-8f));
    return max(0.5f * log2(omegaS / texel0) + 1.0f, 0.0f);
}

// One sample of the split-sum DFG integral (Karis 2013) at n.v = nv for alpha, from u:
// the terms (A, B) with integral of f_ss cos = f0 A + f90 B over the hemisphere, estimated
// from half vectors drawn with density D (h.n), so each sample weighs V 4 (v.h)(n.l) / (n.h).
CHIARO_FN vec2 dfgSample(float nv, float alpha, vec2 u) {
    vec3 v = vec3(sqrt(max(1.0f - nv * nv, 0.0f)), 0.0f, nv);
    vec3 h = ggxSampleHalfVector(u, alpha);
    float vh = dot(v, h);
    vec3 l = 2.0f * vh * h - v;
    float nl = l.z;
    if (nl <= 0.0f || vh <= 0.0f) return vec2(0.0f, 0.0f);
    float w = smithVisibility(nv, nl, alpha) * 4.0f * vh * nl / max(h.z, 1e-7f);
    float fc = pow(1.0f - vh, 5.0f);
    return vec2((1.0f - fc) * w, fc * w);
}

// The environment's specular reflectance from the DFG terms, single scattering only, and
// the multiple-scattering compensation that restores the energy single-scattering GGX loses
// at high roughness (Turquin 2019; Fdez-Aguera 2019): E_ss = A + B is the directional albedo
// of a white (F = 1) surface, so the lost part is 1 - E_ss, returned in proportion to f0.
CHIARO_FN vec3 environmentSpecular(vec3 f0, float f90, vec2 dfg) {
    return f0 * dfg.x + vec3(f90 * dfg.y, f90 * dfg.y, f90 * dfg.y);
}
CHIARO_FN vec3 multiScatterCompensation(vec3 f0, vec2 dfg) {
    float ess = max(dfg.x + dfg.y, 1e-4f);
    return vec3(1.0f, 1.0f, 1.0f) + f0 * (1.0f / ess - 1.0f);
}

#endif
