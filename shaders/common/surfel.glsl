// Surface splatting (Zwicker, Pfister, van Baar & Gross 2001, "Surface splatting"; the
// per-pixel form of Botsch, Hornung, Zwicker & Kobbelt 2005, "High-quality surface splatting
// on today's GPUs"): each surfel is an object-space disk whose reconstruction kernel is a
// Gaussian of its radius; a pixel's view ray is intersected with the disk's plane and the
// kernel evaluated at the hit (perspective-correct, no screen-space approximation of the
// projection). A visibility pass keeps the nearest surface's depth pushed back by a fraction
// of a radius; an accumulation pass sums the kernel-weighted attributes of every splat within
// that band; a normalisation divides by the summed weight. Shared by the splat shaders
// (shaders/passes/gbuffer/surfel.*) and the tests.
#ifndef CHIARO_SURFEL_GLSL
#define CHIARO_SURFEL_GLSL

// The hit of the view ray through view-space direction `dir` (from the eye at the origin)
// with the disk at `centre`, normal `normal`, radius `radius`: (t along dir, squared distance
// from the centre in radii). t ≤ 0 where the ray runs along the plane or behind the eye.
CHIARO_FN vec2 surfelRayHit(vec3 dir, vec3 centre, vec3 normal, float radius) {
    float denom = dot(dir, normal);
    if (abs(denom) < 1e-8f) return vec2(-1.0f, 2.0f);
    float t = dot(centre, normal) / denom;
    vec3 p = dir * t - centre;
    return vec2(t, dot(p, p) / (radius * radius));
}

// The reconstruction kernel at squared distance d2 (in radii): a Gaussian cut at the rim,
// exp(−2 d²) (0.135 at the edge), 0 beyond.
CHIARO_FN float surfelWeight(float d2) {
    return d2 <= 1.0f ? exp(-2.0f * d2) : 0.0f;
}

// EWA's screen-space low-pass filter, in Botsch et al. 2005's approximation: a pixel's
// squared distance from a splat is the smaller of the object-space one (in radii) and its
// distance from the splat's projected centre (in kSurfelLowpassPixels), so no splat covers less
// than a disk of that radius on screen. Sub-pixel splats (a far or dense cloud) are then
// filtered over their neighbours rather than aliased or lost between pixel centres; splats
// larger than that on screen are untouched.
CHIARO_CONST float kSurfelLowpassPixels = 1.0f;

CHIARO_FN float surfelDistance2(float objectD2, vec2 pixel, vec2 centrePixel) {
    vec2 d = (pixel - centrePixel) / kSurfelLowpassPixels;
    return min(objectD2, dot(d, d));
}

// The half side, in the disk's plane, of the square drawn for a splat of `radius` at view
// depth `depth` (> 0) whose plane makes cosine `facing` with the view ray, so that it covers
// the disk and the low-pass filter's disk: `pixelSize` is a pixel's width at depth 1
// (2 / (projection[1][1] · height)); the square widens as the disk turns away, up to 4×.
CHIARO_FN float surfelHalfSide(float radius, float depth, float facing, float pixelSize) {
    float lowpass = kSurfelLowpassPixels * pixelSize * depth / max(abs(facing), 0.25f);
    return max(radius, lowpass);
}

// How far behind the nearest splat a splat still blends, in its radii: the visibility pass
// writes the depth this far back.
CHIARO_CONST float kSurfelDepthBand = 0.5f;

#endif
