// Direct volume rendering (the emission–absorption model with single scattering; Max 1995,
// "Optical models for direct volume rendering"): the formulas of the GPU ray marcher
// (shaders/passes/volume/volume_march.comp) and of its CPU reference
// (chiaro/volume/dvr_reference.h), written once (CHIARO_FN). Units: extinction σ in 1/world
// unit, illuminance in lux, radiance in cd/m².
//
// A transfer function gives each value an albedo (rgb) and an extinction σ. A step of
// length Δ through a sample absorbs α = 1 − exp(−σΔ) of the light behind it: the opacity
// correction 1 − (1 − α₀)^(Δ/Δ₀) of a transfer function authored as opacity α₀ per step Δ₀
// is this with σ = −ln(1 − α₀)/Δ₀, so the image does not depend on the step (a homogeneous
// slab of thickness d transmits exp(−σd) at any step; the last, partial step is marched at
// its own length). Front to back: C += T α L_s, T ·= 1 − α; the march ends where T falls
// below a threshold, or at the scene's depth (geometry inside the volume hides what lies
// behind it).
#ifndef CHIARO_DVR_GLSL
#define CHIARO_DVR_GLSL

// The opacity of a step of length `step` through extinction `sigma`.
CHIARO_FN float dvrStepOpacity(float sigma, float step) {
    return 1.0f - exp(-sigma * step);
}

// The extinction that gives opacity `alpha0` per distance `step0` (a transfer function's
// control points are authored as opacity per unit distance). alpha0 < 1.
CHIARO_FN float dvrExtinction(float alpha0, float step0) {
    return -log(1.0f - min(alpha0, 0.999999f)) / step0;
}

// How much a sample shades like a surface: 0 in a homogeneous region (the isotropic phase
// function), 1 where the gradient is at least `surfaceGradient` (value units per world
// unit; Lambert on the gradient's normal).
CHIARO_FN float dvrSurfaceWeight(float gradientMagnitude, float surfaceGradient) {
    return clamp(gradientMagnitude / surfaceGradient, 0.0f, 1.0f);
}

// The radiance a sample sends towards the eye, cd/m²: its albedo times the sun's light
// (E lux from direction `toSun`; Lambert's cos/π on the outward normal `normal` blended with
// the isotropic phase 1/4π by `surface`) and the sky's ambient radiance (either way, a
// uniform sky's radiance times the albedo).
CHIARO_FN vec3 dvrSampleRadiance(vec3 albedo, vec3 normal, float surface, vec3 toSun,
                                 vec3 sunIlluminance, vec3 ambient) {
    float lambert = max(dot(normal, toSun), 0.0f) / 3.14159265f;
    float phase = surface * lambert + (1.0f - surface) / (4.0f * 3.14159265f);
    return albedo * (sunIlluminance * phase + ambient);
}

// The transfer function's texture coordinate for value v: its table spans [lo, lo + 1/scale]
// over `entries` texels whose centres lie at the control range's ends.
CHIARO_FN float dvrTransferCoordinate(float v, float lo, float scale, float entries) {
    float t = clamp((v - lo) * scale, 0.0f, 1.0f);
    return (t * (entries - 1.0f) + 0.5f) / entries;
}

// A two-dimensional transfer function's row coordinate for gradient magnitude m (value units
// per world unit): its `rows` texels span |∇v| in [0, 1/scale]. 0.5 with one row.
CHIARO_FN float dvrGradientCoordinate(float m, float scale, float rows) {
    float t = clamp(m * scale, 0.0f, 1.0f);
    return (t * (rows - 1.0f) + 0.5f) / rows;
}

// Pre-integration (Engel, Kraus & Ertl 2001, "High-quality pre-integrated volume rendering
// using hardware-accelerated pixel shading"): a segment of length `len` whose value runs
// linearly from vf to vb absorbs exp(−len · mean σ over [vf, vb]), and that mean is a
// difference of the integral Σ(v) = ∫ σ dv: (Σ(vb) − Σ(vf)) / (vb − vf), exact whatever the
// transfer function does between the samples (a thin peak the samples step over is still
// crossed). Its albedo is the σ-weighted mean, ΔA/ΔΣ with A(v) = ∫ σ a dv (the colour's
// attenuation inside the segment neglected, as in the paper's fast variant). `sf`, `sb`: the
// integrals (rgb A, a Σ) at the segment's ends, from the table's range; beyond the range the
// transfer function is constant (σ = sigmaLo below it, sigmaHi above: added here). `mid`:
// the transfer function at the mean value, used when the values are too close to divide.
// Returns (albedo, optical depth). A two-dimensional function is integrated along value in
// the row of the segment's |∇v| (the back sample's), held over the segment.
CHIARO_FN vec4 dvrPreintegrated(float len, float vf, float vb, vec4 sf, vec4 sb, vec4 mid,
                                float lo, float hi, float sigmaLo, float sigmaHi) {
    float span = hi - lo;
    float dv = vb - vf;
    if (abs(dv) <= 1e-4f * span) return vec4(vec3(mid), mid.w * len);
    float Sf = sf.w + sigmaLo * min(vf - lo, 0.0f) + sigmaHi * max(vf - hi, 0.0f);
    float Sb = sb.w + sigmaLo * min(vb - lo, 0.0f) + sigmaHi * max(vb - hi, 0.0f);
    float dS = Sb - Sf;
    float tau = max(len * dS / dv, 0.0f);
    vec3 albedo = abs(dS) > 1e-12f ? clamp((vec3(sb) - vec3(sf)) / (sb.w - sf.w + 1e-30f), 0.0f, 1.0f)
                                   : vec3(mid);
    if (abs(sb.w - sf.w) <= 1e-12f) albedo = vec3(mid); // both ends beyond the range
    return vec4(albedo, tau);
}

// The stretch [t0, t1] of the ray o + t d (world; d of unit length) inside the box of sample
// centres [0, size − 1] of a volume, in world distance: found in index space, where the ray
// is M o + t M d. Empty (t0 ≥ t1) when it misses.
CHIARO_FN vec2 dvrBoxInterval(mat4 worldToIndex, vec3 size, vec3 o, vec3 d) {
    vec3 oi = vec3(worldToIndex * vec4(o, 1.0f));
    vec3 di = vec3(worldToIndex * vec4(d, 0.0f));
    float t0 = 0.0f, t1 = 3.0e38f;
    for (int a = 0; a < 3; ++a) {
        float hi = size[a] - 1.0f;
        if (abs(di[a]) < 1e-20f) {
            if (oi[a] < 0.0f || oi[a] > hi) return vec2(1.0f, 0.0f);
            continue;
        }
        float ta = (0.0f - oi[a]) / di[a], tb = (hi - oi[a]) / di[a];
        t0 = max(t0, min(ta, tb));
        t1 = min(t1, max(ta, tb));
    }
    return vec2(t0, t1);
}

// The world distance at which the ray o + t d leaves brick `b` (cells [b B, (b + 1) B) of
// the index space; empty-space skipping jumps there).
CHIARO_FN float dvrBrickExit(mat4 worldToIndex, vec3 o, vec3 d, vec3 b, float B) {
    vec3 oi = vec3(worldToIndex * vec4(o, 1.0f));
    vec3 di = vec3(worldToIndex * vec4(d, 0.0f));
    float t = 3.0e38f;
    for (int a = 0; a < 3; ++a) {
        if (abs(di[a]) < 1e-20f) continue;
        float face = di[a] > 0.0f ? (b[a] + 1.0f) * B : b[a] * B;
        t = min(t, (face - oi[a]) / di[a]);
    }
    return t;
}

// The light volume's texture coordinate for index-space point q: its samples span the box of
// sample centres [0, size − 1] with `lightSize` samples, the first and last on the faces.
CHIARO_FN vec3 dvrLightCoordinate(vec3 q, vec3 size, vec3 lightSize) {
    return (q / (size - 1.0f) * (lightSize - 1.0f) + 0.5f) / lightSize;
}

// Where a sample at index-space point q reads the light volume: 1.5 of its cells out along
// the sample's outward normal (−gradient, index space `g`), so that a surface does not read
// the shadow of the material just behind it, which the coarse grid's filter blurs into it
// (banding, as shadow acne on a surface).
CHIARO_FN vec3 dvrLightPoint(vec3 q, vec3 g, vec3 size, vec3 lightSize) {
    float len = length(g);
    if (len <= 0.0f) return q;
    vec3 cell = (size - 1.0f) / max(lightSize - 1.0f, vec3(1.0f));
    return q - g / len * (1.5f * max(cell.x, max(cell.y, cell.z)));
}

// A per-pixel fraction in [0, 1) for the march's start (Jimenez's interleaved gradient
// noise), moved along the golden ratio's sequence from frame to frame.
CHIARO_FN float dvrJitter(ivec2 pixel, int frame) {
    float ign = fract(52.9829189f * fract(0.06711056f * float(pixel.x) + 0.00583715f * float(pixel.y)));
    return fract(ign + 0.61803399f * float(frame));
}

#endif
