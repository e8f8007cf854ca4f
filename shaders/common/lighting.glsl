// Photometric lighting shared by the deferred lighting pass (GLSL) and its CPU reference
// (C++). Units: luminous intensity in candela, illuminance in lux, luminance in cd/m^2.
// A Lambertian surface of albedo rho under illuminance E has luminance rho * E / pi.
#ifndef CHIARO_LIGHTING_GLSL
#define CHIARO_LIGHTING_GLSL

CHIARO_CONST float kPi = 3.14159265f;

// Shading models, as the G-buffer stores them (material.a · 255) and chiaro::ShadingModel
// names them.
CHIARO_CONST int kShadingMetallicRoughness = 0; // glTF metallic-roughness PBR
CHIARO_CONST int kShadingPhong = 1;             // the lecture's Phong model

// Octahedral encoding of unit normals into [-1,1]^2 (Cigolle et al. 2014, "A Survey of
// Efficient Representations for Independent Unit Vectors"), stored in RG16_SNORM.
CHIARO_FN vec2 octWrap(vec2 v) {
    return vec2((1.0f - abs(v.y)) * (v.x >= 0.0f ? 1.0f : -1.0f),
                (1.0f - abs(v.x)) * (v.y >= 0.0f ? 1.0f : -1.0f));
}
CHIARO_FN vec2 octEncode(vec3 n) {
    n = n / (abs(n.x) + abs(n.y) + abs(n.z));
    vec2 e = vec2(n.x, n.y);
    return n.z >= 0.0f ? e : octWrap(e);
}
CHIARO_FN vec3 octDecode(vec2 e) {
    vec3 n = vec3(e.x, e.y, 1.0f - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0f);
    n.x += n.x >= 0.0f ? -t : t;
    n.y += n.y >= 0.0f ? -t : t;
    return normalize(n);
}

// Smooth cut-off of a punctual light at its range (the window of Karis 2013, "Real
// Shading in Unreal Engine 4"): 1 well inside, 0 at the range; range <= 0 means none.
CHIARO_FN float rangeWindow(float distance, float range) {
    if (range <= 0.0f) return 1.0f;
    float x = distance / range;
    float x4 = x * x * x * x;
    float w = clamp(1.0f - x4, 0.0f, 1.0f);
    return w * w;
}

// Illuminance (lux) at a surface with normal n from a point light of intensity I (cd) at
// offset toLight (surface to light): E = I cos(theta) / r^2, windowed by the range.
CHIARO_FN float pointIlluminance(float intensity, vec3 toLight, vec3 n, float range) {
    float r2 = dot(toLight, toLight);
    float r = sqrt(r2);
    float cosTheta = max(dot(n, toLight / r), 0.0f);
    return intensity * cosTheta / max(r2, 1e-8f) * rangeWindow(r, range);
}

// Spot cone (KHR_lights_punctual): full inside the inner cone, zero outside the outer,
// smooth in between. `spotDir` points from the light into the scene.
CHIARO_FN float spotFactor(vec3 toLight, vec3 spotDir, float cosInner, float cosOuter) {
    float c = dot(-normalize(toLight), spotDir);
    float t = clamp((c - cosOuter) / max(cosInner - cosOuter, 1e-4f), 0.0f, 1.0f);
    return t * t;
}

// GGX / Trowbridge-Reitz specular with Smith height-correlated visibility and Schlick
// Fresnel (Filament's formulation). alpha = roughness^2. Returns the BRDF's specular
// lobe for unit vectors n, v (to the eye), l (to the light).
CHIARO_FN vec3 ggxSpecular(vec3 n, vec3 v, vec3 l, float roughness, vec3 f0, float f90) {
    vec3 h = normalize(v + l);
    float nv = max(dot(n, v), 1e-4f);
    float nl = max(dot(n, l), 0.0f);
    float nh = max(dot(n, h), 0.0f);
    float lh = max(dot(l, h), 0.0f);
    float a = max(roughness * roughness, 2e-3f);
    float a2 = a * a;
    float d = nh * nh * (a2 - 1.0f) + 1.0f;
    float D = a2 / (kPi * d * d);
    float gv = nl * sqrt(nv * nv * (1.0f - a2) + a2);
    float gl = nv * sqrt(nl * nl * (1.0f - a2) + a2);
    float V = 0.5f / max(gv + gl, 1e-6f);
    float fc = pow(1.0f - lh, 5.0f);
    vec3 F = f0 + (vec3(f90, f90, f90) - f0) * fc;
    return D * V * F;
}

// Outgoing luminance (cd/m^2) of a surface lit with illuminance E (lux, already including
// cos theta) from direction l. Diffuse: base * (1 - metallic) / pi. Specular: GGX with
// F0 = mix(0.04 * specular, base, metallic) and F90 = specular (KHR_materials_specular),
// so specular = 0 gives a pure Lambertian surface.
CHIARO_FN vec3 shadeLight(vec3 base, float metallic, float roughness, float specular, vec3 n,
                          vec3 v, vec3 l, float E) {
    vec3 diffuse = base * ((1.0f - metallic) / kPi);
    vec3 f0 = mix(vec3(0.04f * specular), base, metallic);
    float f90 = mix(specular, 1.0f, metallic);
    float nl = max(dot(n, l), 0.0f);
    vec3 spec = nl > 0.0f ? ggxSpecular(n, v, l, roughness, f0, f90) : vec3(0.0f);
    return (diffuse + spec) * E;
}

// The lecture's Phong model, energy-normalised so it is photometric: diffuse rho / pi plus
// a specular lobe ks (s + 2) / (2 pi) (r . v)^s, with r the mirror of l about n. The
// exponent comes from the roughness as for Blinn-Phong vs Beckmann: s = 2 / alpha^2 - 2,
// alpha = roughness^2. The ambient term is added by the caller (base * ambient * AO).
CHIARO_FN vec3 shadePhong(vec3 base, float ks, float roughness, vec3 n, vec3 v, vec3 l, float E) {
    float a = max(roughness * roughness, 2e-2f);
    float s = 2.0f / (a * a) - 2.0f;
    vec3 r = 2.0f * dot(n, l) * n - l;
    float rv = max(dot(r, v), 0.0f);
    float spec = ks * (s + 2.0f) / (2.0f * kPi) * pow(rv, s);
    return (base / kPi + vec3(spec, spec, spec)) * E;
}

// The ambient luminance a Lambertian surface reflects (per unit albedo) under a sky of
// luminance `sky` over the upper hemisphere and `ground` over the lower one: E/pi =
// sky (1 + cosUp)/2 + ground (1 - cosUp)/2 with cosUp = n.up, exact (the view factors of
// a tilted plane). sky = ground is the uniform ambient. With screen-space AO, n is GTAO's
// bent normal: the mean open direction, which leans away from what occludes.
CHIARO_FN vec3 hemisphereAmbient(vec3 sky, vec3 ground, float cosUp) {
    float t = clamp(0.5f + 0.5f * cosUp, 0.0f, 1.0f);
    return sky * t + ground * (1.0f - t);
}

// The ambient's specular part: the GGX lobe integrated against a uniform environment, in
// the analytic fit of Karis 2014 ("Physically Based Shading on Mobile", after Lazarov
// 2013): f0 A + f90 B with (A, B) functions of the roughness and n.v.
CHIARO_FN vec3 envBrdfApprox(vec3 f0, float f90, float roughness, float nv) {
    vec4 r = roughness * vec4(-1.0f, -0.0275f, -0.572f, 0.022f) + vec4(1.0f, 0.0425f, 1.04f, -0.04f);
    float a004 = min(r.x * r.x, exp2(-9.28f * nv)) * r.x + r.y;
    float A = -1.04f * a004 + r.z;
    float B = 1.04f * a004 + r.w;
    return f0 * A + vec3(f90 * B, f90 * B, f90 * B);
}

// The solid angle shared by two spherical caps with cosines of their half-angles cos1,
// cos2 and axes cosD apart, over 2 pi: Oat & Sander 2007's smooth approximation of the
// exact lens (full overlap and disjoint caps are exact).
CHIARO_FN float sphericalCapsOverlap(float cos1, float cos2, float cosD) {
    float r1 = acos(clamp(cos1, -1.0f, 1.0f));
    float r2 = acos(clamp(cos2, -1.0f, 1.0f));
    float d = acos(clamp(cosD, -1.0f, 1.0f));
    float smaller = 1.0f - max(cos1, cos2); // the smaller cap's area / (2 pi)
    if (min(r1, r2) <= max(r1, r2) - d) return smaller; // one inside the other
    if (r1 + r2 <= d) return 0.0f;
    float delta = abs(r1 - r2);
    float x = 1.0f - clamp((d - delta) / max(r1 + r2 - delta, 1e-4f), 0.0f, 1.0f);
    return smaller * x * x * (3.0f - 2.0f * x);
}

// Specular occlusion from a bent normal (Jimenez et al. 2016, sec. 6): the fraction of the
// specular cone (around the mirror direction, aperture from the roughness: cos = 10^-(r^2),
// as Filament) inside the visibility cone (around the bent normal, aperture cos =
// sqrt(1 - visibility): a cone of half-angle a holds the cosine-weighted fraction sin^2 a).
CHIARO_FN float specularOcclusionCones(vec3 bent, vec3 mirror, float visibility,
                                       float roughness) {
    float cosV = sqrt(max(1.0f - visibility, 0.0f));
    // A mirror's lobe is a point: kept as a cone of ~1° so that the overlap's ratio stays
    // defined (inside the visibility cone: 1; outside: 0).
    float cosS = min(exp2(-3.321928f * roughness * roughness), 0.9998f);
    float so = sphericalCapsOverlap(cosV, cosS, dot(bent, mirror)) / max(1.0f - cosS, 1e-4f);
    return clamp(so, 0.0f, 1.0f);
}

// Specular occlusion from the AO alone (Lagarde & de Rousiers 2014, "Moving Frostbite to
// PBR"): for methods without a bent normal.
CHIARO_FN float specularOcclusionLagarde(float nv, float visibility, float roughness) {
    float so = pow(nv + visibility, exp2(-16.0f * roughness - 1.0f)) - 1.0f + visibility;
    return clamp(so, 0.0f, 1.0f);
}

// Ambient occlusion's multi-bounce approximation, GTAO's fit (Jimenez et al. 2016, eq. 10): the visibility a surface of
// albedo rho effectively shows once light bounces between it and its occluders.
CHIARO_FN vec3 gtaoMultiBounce(float visibility, vec3 albedo) {
    vec3 a = 2.0404f * albedo - vec3(0.3324f);
    vec3 b = -4.7951f * albedo + vec3(0.6417f);
    vec3 c = 2.7552f * albedo + vec3(0.6903f);
    float x = visibility;
    return max(vec3(x), ((x * a + b) * x + c) * x);
}

#endif
