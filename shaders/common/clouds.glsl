// Volumetric clouds (Schneider 2015, "The real-time volumetric cloudscapes of Horizon Zero
// Dawn", SIGGRAPH; Hillaire 2016, "Physically based sky, atmosphere and cloud rendering in
// Frostbite"): the formulas of the cloud passes (shaders/passes/clouds/) that do not touch a
// texture, written as the shared headers are (CHIARO_FN) so that C++ tests call the same
// code. Units: metres, extinction in 1/m, phase in 1/sr, illuminance in lux, radiance cd/m².
#ifndef CHIARO_CLOUDS_GLSL
#define CHIARO_CLOUDS_GLSL

// Henyey–Greenstein's phase and the energy-conserving step are the fog's.
#include "common/fog.glsl"

// The planet's radius, m: the cloud layer is a spherical shell over it, so that it meets the
// horizon as the real one does (a flat slab would stretch it to infinity there).
CHIARO_CONST float kCloudPlanetRadius = 6360000.0f;

// x from [a, b] to [c, d], not clamped (Schneider's remap: the noise shapes are built of it).
CHIARO_FN float cloudRemap(float x, float a, float b, float c, float d) {
    return c + (x - a) / (b - a) * (d - c);
}

// The distances along a ray from a point at height `height` (m above the ground) with
// vertical direction cosine `mu` (the unit direction's up component) to the sphere of
// radius R + `shell` around the planet's centre: (near, far) roots, or far < 0 when the ray
// misses it. The planet's centre is straight below the point.
CHIARO_FN vec2 cloudShellHits(float height, float mu, float shell) {
    float r = kCloudPlanetRadius + height, R = kCloudPlanetRadius + shell;
    // |o + t d|² = R² with |o| = r, o·d = r mu: t² + 2 r mu t + r² − R² = 0, with c = r² − R²
    // formed as (r − R)(r + R) so that it keeps its digits when r ≈ R. The root of the larger
    // magnitude is −b − sign(b) s, the other c / that (Numerical Recipes' form: −b + s
    // would cancel to a few metres' error looking straight up).
    float b = r * mu, c = (r - R) * (r + R);
    float disc = b * b - c;
    if (disc < 0.0f) return vec2(-1.0f, -1.0f);
    float s = sqrt(disc);
    float q = b > 0.0f ? -b - s : -b + s;
    if (q == 0.0f) return vec2(0.0f, 0.0f);
    float t0 = q, t1 = c / q;
    return vec2(min(t0, t1), max(t0, t1));
}

// The stretch of a ray through the cloud layer [bottom, top] (m above the ground) from a
// point at `height` with up component `mu`, clipped to [0, maxDistance]: (t0, t1), empty
// (t1 <= t0) where it sees none of it (below the horizon from under the layer: the ground).
CHIARO_FN vec2 cloudLayerSpan(float height, float mu, float bottom, float top, float maxDistance) {
    vec2 inner = cloudShellHits(height, mu, bottom);
    vec2 outer = cloudShellHits(height, mu, top);
    vec2 ground = cloudShellHits(height, mu, 0.0f);
    float t0 = 0.0f, t1 = 0.0f;
    if (height < bottom) { // under the layer: from the inner shell out to the outer one
        bool blocked = mu < 0.0f && ground.y > 0.0f; // the ground is in the way
        t0 = inner.y;
        t1 = outer.y;
        if (blocked) t1 = t0;
    } else if (height <= top) { // inside it: to the outer shell, or down to the inner one
        t0 = 0.0f;
        t1 = inner.x > 0.0f ? inner.x : outer.y;
    } else { // above it: from the outer shell in to the inner one (or out again)
        if (outer.y < 0.0f || outer.x < 0.0f) return vec2(0.0f, 0.0f);
        t0 = outer.x;
        t1 = inner.x > 0.0f ? inner.x : outer.y;
    }
    t0 = clamp(t0, 0.0f, maxDistance);
    t1 = min(t1, maxDistance);
    return vec2(t0, max(t1, t0));
}

// The altitude (m) of a point at `rel` from the ground straight below the planet's point
// of contact (x, z across, y up): sqrt((R + y)² + x² + z²) − R, written as (2Ry + y² + x² +
// z²) / (sqrt(...) + R) so that floats keep it to a few mm where the direct form rounds to
// the metre (R is 6.4e6 m).
CHIARO_FN float cloudAltitude(vec3 rel) {
    float R = kCloudPlanetRadius;
    float across = rel.x * rel.x + rel.z * rel.z;
    float ry = R + rel.y;
    return (2.0f * R * rel.y + rel.y * rel.y + across) / (sqrt(ry * ry + across) + R);
}

// Where in the layer a height lies, 0 at its bottom and 1 at its top.
CHIARO_FN float cloudHeightFraction(float altitude, float bottom, float top) {
    return clamp((altitude - bottom) / (top - bottom), 0.0f, 1.0f);
}

// The vertical profile of a cloud type (Schneider 2015): 0 stratus (a thin sheet low in the
// layer), 0.5 stratocumulus, 1 cumulus (a tall tower); between them the profiles blend. A
// trapezoid over the height fraction h: rising over [a, b], flat, falling over [c, d]
// (smoothly).
CHIARO_FN float cloudHeightGradient(float type, float h) {
    vec4 stratus = vec4(0.0f, 0.05f, 0.1f, 0.2f);
    vec4 stratocumulus = vec4(0.0f, 0.1f, 0.3f, 0.5f);
    vec4 cumulus = vec4(0.0f, 0.08f, 0.6f, 0.95f);
    vec4 p = type < 0.5f ? mix(stratus, stratocumulus, type * 2.0f)
                         : mix(stratocumulus, cumulus, type * 2.0f - 1.0f);
    float rise = clamp((h - p.x) / (p.y - p.x), 0.0f, 1.0f);
    float fall = clamp((p.w - h) / (p.w - p.z), 0.0f, 1.0f);
    // Smoothstep ramps: a linear one leaves a crease where it meets the flat part, which
    // shows as a flat top seen from afar.
    return rise * rise * (3.0f - 2.0f * rise) * fall * fall * (3.0f - 2.0f * fall);
}

// The local coverage, 0..1, from the weather map's field w and the user's coverage C (0: a
// clear sky .. 1: overcast): a ramp of width 1/4 from w = 1 − C, so that C = 0 is clear and
// C = 1 covers three quarters of the map fully and the rest partly. The field's histogram is
// equalised when it is made (w is uniform on 0..1), so the share of the sky under clouds
// grows about as C does (docs/rendering.md has the measured curve).
CHIARO_FN float cloudCoverage(float w, float coverage) {
    return clamp(4.0f * w + 4.0f * coverage - 4.0f, 0.0f, 1.0f);
}

// The cloud's shape, 0..1, from the base noise (Perlin–Worley `pw` and its low-frequency
// Worley fBm `worley`), the height gradient and the coverage (Schneider 2015): the base
// shape dilated by the Worley fBm, cut to the type's profile, and eroded where the coverage
// is thin (so that a thin coverage leaves small, thin clouds rather than faint big ones).
CHIARO_FN float cloudBaseShape(float pw, float worley, float gradient, float coverage) {
    if (coverage <= 0.0f) return 0.0f;
    float base = cloudRemap(pw, -(1.0f - worley), 1.0f, 0.0f, 1.0f) * gradient;
    return clamp(cloudRemap(base, 1.0f - coverage, 1.0f, 0.0f, 1.0f), 0.0f, 1.0f) * coverage;
}

// The base shape's edges eroded by the high-frequency detail fBm (0..1): wispy at the
// bottom, billowy at the top (the detail inverted with height).
CHIARO_FN float cloudErode(float base, float detail, float h) {
    float d = mix(detail, 1.0f - detail, clamp(h * 10.0f, 0.0f, 1.0f));
    return clamp(cloudRemap(base, d * 0.2f, 1.0f, 0.0f, 1.0f), 0.0f, 1.0f);
}

// The clouds' phase (1/sr, integrating to 1): a strong forward lobe (the silver lining
// towards the sun) and a weaker backward one, blended (Hillaire 2016's two-lobe HG). θ is
// between the sunlight's direction of travel and the scattered light's (towards the eye);
// `g` scales both lobes' asymmetry (the multiple-scattering octaves lower it).
CHIARO_FN float cloudPhase(float cosTheta, float g) {
    return mix(henyeyGreenstein(cosTheta, 0.8f * g), henyeyGreenstein(cosTheta, -0.3f * g), 0.3f);
}

// Multiple scattering, approximated (Wrenninge et al. 2013, "Oz: the great and volumetric";
// Hillaire 2016): the single-scattering sum repeated for N octaves, octave i with its
// scattering scaled by a^i, the optical depth to the sun by b^i and the phase's asymmetry
// by c^i (a, b, c = 0.5): light that scattered several times inside the cloud reaches
// deeper and is less directional. Not energy conserving: unshadowed (τ = 0) the octaves
// scatter Σ a^i = 1.75 times what single scattering does; they stand for the light the
// march's single scattering misses inside thick cloud (a <= b keeps the added light below
// what it would be with b = 1; Hillaire 2016), so thin wisps are too bright by up to that.
// Returns the factor that multiplies σ_s E_sun: Σ a^i p(cosθ, c^i) e^(−b^i τ).
CHIARO_FN float cloudSunScattering(float cosTheta, float tau, int octaves) {
    float sum = 0.0f, a = 1.0f, b = 1.0f, c = 1.0f;
    for (int i = 0; i < octaves; ++i) {
        sum += a * cloudPhase(cosTheta, c) * exp(-b * tau);
        a *= 0.5f;
        b *= 0.5f;
        c *= 0.5f;
    }
    return sum;
}

// Schneider 2015's "powder" term: a cloud's edges that face away from the viewer's side of
// the sun look darker, because little light has scattered into them yet (in-scattering
// probability 1 − e^(−2τ) for the light's optical depth τ). Not physical (it removes
// energy): `strength` 0 leaves it out; it fades out looking towards the sun (cosθ → 1),
// where the edges are bright. A factor on the sun's scattered light.
CHIARO_FN float cloudPowder(float tau, float cosTheta, float strength) {
    float powder = 1.0f - exp(-2.0f * tau);
    return mix(1.0f, powder, strength * (0.5f - 0.5f * cosTheta));
}

#endif
