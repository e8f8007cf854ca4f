// Screen-space ambient occlusion estimators, shared by the GPU pass (shaders/passes/ssao/
// estimate.comp) and its CPU execution on a read-back G-buffer (chiaro/render/passes/ssao/ssao_cpu.h).
// Each returns accessibility as chiaro defines it (1 open, 0 occluded), for the pixel
// centre `pixel` (level-0 pixels, OpenGL rows: y grows upwards) whose view-space position
// is P (the camera looks down -Z) and unit view-space normal n.
//
// The includer provides, before including this file, the depth source:
//   SsaoDepthSource                 an opaque handle (an int in GLSL, a struct in C++)
//   float ssaoFetchDepth(SsaoDepthSource src, vec2 pixel, int lod)
//       linear view depth (> 0) of the texel covering `pixel` in MIP level `lod`,
//       clamped to the image's edge (as a GPU's clamp-to-edge sampler: the classic
//       screen-edge error the guard band removes)
//   float ssaoFetchBlurredDepth(SsaoDepthSource src, vec2 pixel)
//       the same from a Gaussian-blurred depth (the lecture's halo fix)
// Per-pixel noise comes in as two numbers in [0, 1) (see shaders/common/ssao_noise.glsl); the
// estimators themselves are deterministic.
#ifndef CHIARO_SSAO_GLSL
#define CHIARO_SSAO_GLSL

#include "common/sampling.glsl"
#include "common/ssao_noise.glsl"
#include "common/ssao_params.glsl"
#include "common/view_position.glsl"

CHIARO_CONST float kSsaoPi = 3.14159265f;
CHIARO_CONST float kSsaoHalfPi = 1.57079633f;
// Additive recurrence constants: the golden ratio's fraction and Roberts' R2 sequence.
CHIARO_CONST float kGolden = 0.618033989f;
CHIARO_CONST float kR2x = 0.754877666f;
CHIARO_CONST float kR2y = 0.569840291f;

// Pixel (level 0, continuous) and linear depth to a view-space position.
CHIARO_FN vec3 ssaoViewPosition(SsaoCamera cam, vec2 pixel, float depth) {
    return viewPositionFromDepth(pixel, cam.size, cam.ndcToView, depth);
}

// View-space position to pixel coordinates (level 0).
CHIARO_FN vec2 ssaoProject(SsaoCamera cam, vec3 v) {
    float w = max(-v.z, 1e-6f);
    vec2 ndc = vec2(v.x / (w * cam.ndcToView.x), v.y / (w * cam.ndcToView.y));
    return (ndc * 0.5f + 0.5f) * cam.size;
}

// Pixels covered by a length `worldLength` at depth `depth` (vertical scale).
CHIARO_FN float ssaoPixelsPerUnit(SsaoCamera cam, float depth) {
    return cam.size.y / (2.0f * cam.ndcToView.y * max(depth, 1e-6f));
}

// The occluder depth at a sample, with the lecture's halo fix when enabled: the depth
// buffer is clipped by its blurred copy, so that a sharp depth minimum (the silhouette of
// an object far in front) cannot shadow the background around it.
CHIARO_FN float ssaoOccluderDepth(SsaoDepthSource src, SsaoSettings s, vec2 pixel) {
    float z = ssaoFetchDepth(src, pixel, 0);
    if (s.halo != 0) z = max(z, ssaoFetchBlurredDepth(src, pixel));
    return z;
}

// 1. Crytek SSAO (Mittring 2007), depth only. `samples` points fill the sphere of radius R
// around P (a Fibonacci spiral of directions, radii spread over [0.2 R, R], the whole set
// rotated about the view axis by the noise). A point whose depth is behind the depth
// buffer by dz (in units of R) occludes with the lecture's A(dz) = 1 / (1 + dz^2) for
// dz > epsilon, else 0. On a flat surface about half the sphere is below the surface, so
// the raw estimate 1 - occlusion/N is about 0.5 (a little more, as A < 1); `normalise`
// maps it by min(1, 2 A), which puts a flat floor at 1 and a 90-degree crease (3/4 of the
// sphere inside) at the reference's 0.5.
CHIARO_FN float crytekAo(SsaoDepthSource src, SsaoCamera cam, SsaoSettings s, vec3 P,
                         vec2 noise) {
    float occlusion = 0.0f;
    float n = float(s.samples);
    for (int i = 0; i < s.samples; ++i) {
        float fi = float(i);
        float z = 1.0f - 2.0f * (fi + 0.5f) / n;
        float rxy = sqrt(max(1.0f - z * z, 0.0f));
        float phi = 2.0f * kSsaoPi * fract(fi * (1.0f - kGolden) + noise.x);
        float r = s.radius * (0.2f + 0.8f * fract(fi * kR2x + noise.y));
        vec3 S = P + r * vec3(rxy * cos(phi), rxy * sin(phi), z);
        if (-S.z <= 1e-6f) continue; // behind the eye: no depth to compare with
        float zScene = ssaoOccluderDepth(src, s, ssaoProject(cam, S));
        float dz = (-S.z - zScene) / s.radius;
        if (dz > s.bias) occlusion += 1.0f / (1.0f + dz * dz);
    }
    float a = 1.0f - occlusion / n;
    return s.normalise != 0 ? min(1.0f, 2.0f * a) : a;
}

// 2. Normal-oriented hemisphere SSAO (the lecture's ND-buffer version): points in the
// hemisphere of n, cosine-distributed directions (Cranley-Patterson-rotated R2 points
// through the concentric map) at distances spread over (0, R]. A point is occluded when
// the depth buffer is in front of it by more than the bias; a range check fades out
// occluders whose depth is more than R away from P's (to 0 at 2R).
CHIARO_FN float hemisphereAo(SsaoDepthSource src, SsaoCamera cam, SsaoSettings s, vec3 P, vec3 n,
                             vec2 noise) {
    mat3 frame = frameAround(n);
    float occlusion = 0.0f;
    float count = float(s.samples);
    float zP = -P.z;
    for (int i = 0; i < s.samples; ++i) {
        float fi = float(i) + 0.5f;
        vec2 u = fract(vec2(fi * kR2x, fi * kR2y) + noise);
        float t = fract(fi * kGolden + noise.x + noise.y);
        vec3 S = P + (s.radius * max(t, 0.05f)) * (frame * cosineHemisphere(u));
        if (-S.z <= 1e-6f) continue;
        vec2 q = ssaoProject(cam, S);
        float zScene = ssaoOccluderDepth(src, s, q);
        float range = clamp(2.0f - abs(zP - zScene) / s.radius, 0.0f, 1.0f);
        // The occluder must rise above P's tangent plane: S is above it, so P's own
        // surface can only seem to be in front of S through the depth fetch's pixel
        // snapping, which on a slanted floor is worth many times the bias.
        vec3 X = ssaoViewPosition(cam, floor(q) + 0.5f, zScene) - P;
        bool above = dot(X, n) > 1e-4f * length(X);
        if (above && zScene < -S.z - s.bias * s.radius) occlusion += range;
    }
    return 1.0f - occlusion / count;
}

// 3. HBAO (Bavoil & Sainz 2008). Along `samples` screen directions (rotated by the noise),
// march `steps` steps (jittered by the noise) out to R's screen radius, tracking the
// horizon elevation h, which starts at the tangent plane's elevation t plus the tangent
// bias. Each rise of the horizon adds W(r) (sin h_new - sin h_old), and A = 1 - mean over
// directions. The samples of one direction lie in the plane through the eye spanned by
// the view vector V and the screen direction; elevations are measured in that plane from
// the line perpendicular to V (for the centre pixel, the paper's eye-space xy plane),
// through their sines: sin e = dot(d, V) for a unit vector d.
CHIARO_FN float hbaoAo(SsaoDepthSource src, SsaoCamera cam, SsaoSettings s, vec2 pixel, vec3 P,
                       vec3 n, vec2 noise) {
    float radiusPx = min(s.radius * ssaoPixelsPerUnit(cam, -P.z), s.maxPixelRadius);
    if (radiusPx < 1.0f) return 1.0f; // R covers less than a pixel: nothing to see
    vec3 V = normalize(-P);
    float stepPx = radiusPx / float(s.steps + 1);
    float r2 = s.radius * s.radius;
    float cosBias = cos(s.bias), sinBias = sin(s.bias);
    float occlusion = 0.0f;
    for (int d = 0; d < s.samples; ++d) {
        float angle = 2.0f * kSsaoPi * (float(d) + noise.x) / float(s.samples);
        vec3 D = vec3(cos(angle), sin(angle), 0.0f);
        vec3 side = D - V * dot(D, V); // in the plane, perpendicular to V, towards the samples
        vec3 T = cross(cross(side, V), n); // the surface's tangent in the plane
        if (dot(T, side) < 0.0f) T = -T;
        float lt = max(length(T), 1e-6f);
        float sinT = dot(T, V) / lt, cosT = sqrt(max(1.0f - sinT * sinT, 0.0f));
        float sinH = sinT * cosBias + cosT * sinBias; // sin(t + bias)
        float directionOcclusion = 0.0f;
        for (int j = 0; j < s.steps; ++j) {
            vec2 q = pixel + vec2(D.x, D.y) * (stepPx * (float(j) + noise.y + 1.0f));
            vec3 S = ssaoViewPosition(cam, floor(q) + 0.5f, ssaoFetchDepth(src, q, 0));
            vec3 delta = S - P;
            float l2 = dot(delta, delta);
            if (l2 >= r2 || l2 < 1e-12f) continue;
            float sinE = dot(delta, V) / sqrt(l2);
            // On or under the tangent plane a sample cannot raise the horizon; without the
            // test it could, as a sample at a whole pixel lies off the direction's plane
            // (the same as GTAO's, below).
            if (sinE > sinH && dot(delta, n) > 1e-4f * sqrt(l2)) {
                float w = s.falloff > 0.0f ? 1.0f - l2 / r2 : 1.0f;
                directionOcclusion += w * (sinE - sinH);
                sinH = sinE;
            }
        }
        occlusion += directionOcclusion;
    }
    return clamp(1.0f - occlusion / float(s.samples), 0.0f, 1.0f);
}

// Cosine-weighted visible arc between the horizon angle h (measured in the slice plane
// from the view vector) and the projected normal's angle gamma: the GTAO inner integral,
// (cos gamma + 2 h sin gamma - cos(2 h - gamma)) / 4 per side (Jimenez et al. 2016, eq. 7).
CHIARO_FN float gtaoArc(float h, float gamma) {
    return 0.25f * (cos(gamma) + 2.0f * h * sin(gamma) - cos(2.0f * h - gamma));
}

// 4. GTAO (Jimenez, Wu, Pesce & Jarabo 2016, "Practical Realtime Strategies for Accurate
// Indirect Occlusion"; sampling as in Intel's XeGTAO). `samples` slices through the view
// vector, rotated by noise.x; in each, `steps` samples per side at squared-distributed
// distances (jittered by noise.y) find the two horizons, whose cosines are faded to the
// tangent-plane horizon by the distance falloff. The visible arc between them is
// integrated in closed form, cosine-weighted about the normal projected into the slice,
// and weighted by that projection's length: the result estimates the reference's
// cosine-weighted accessibility without sampling its directions. `thickness` > 0 lets the
// horizon sink back (by that fraction per sample) after a sample below it: thin occluders
// then do not shadow all that is behind them. Returns accessibility; `bent` receives the
// cosine-weighted mean unoccluded direction (view space, unit), from the same horizons.
struct GtaoResult {
    float visibility;
    vec3 bent;
};

CHIARO_FN GtaoResult gtaoAo(SsaoDepthSource src, SsaoCamera cam, SsaoSettings s, vec2 pixel,
                            vec3 P, vec3 n, vec2 noise) {
    GtaoResult result;
    result.visibility = 1.0f;
    result.bent = n;
    float radiusPx = min(s.radius * ssaoPixelsPerUnit(cam, -P.z), s.maxPixelRadius);
    if (radiusPx < 1.0f) return result;
    vec3 V = normalize(-P);
    float falloffRange = max(s.falloff, 1e-3f) * s.radius;
    // weight = saturate((R - distance) / falloffRange): 1 inside, 0 beyond R.
    float falloffMul = -1.0f / falloffRange;
    float falloffAdd = s.radius / falloffRange;
    float minS = 1.3f / radiusPx; // the first sample at least 1.3 px away (XeGTAO)
    float visibility = 0.0f, openness = 0.0f;
    vec3 bent = vec3(0.0f, 0.0f, 0.0f);
    for (int slice = 0; slice < s.samples; ++slice) {
        float phi = kSsaoPi * (float(slice) + noise.x) / float(s.samples);
        vec2 omega = vec2(cos(phi), sin(phi)); // screen and view x, y agree (GL rows)
        vec3 direction = vec3(omega.x, omega.y, 0.0f);
        vec3 ortho = normalize(direction - dot(direction, V) * V);
        vec3 axis = normalize(cross(ortho, V));
        vec3 projected = n - axis * dot(n, axis);
        float projectedLength = length(projected);
        if (projectedLength < 1e-6f) continue; // n along the slice's axis: no arc in it
        float signN = dot(ortho, projected) >= 0.0f ? 1.0f : -1.0f;
        float cosN = clamp(dot(projected, V) / projectedLength, -1.0f, 1.0f);
        float gamma = signN * acos(cosN);
        float lowCos0 = cos(gamma + kSsaoHalfPi); // the tangent plane, +omega side
        float lowCos1 = cos(gamma - kSsaoHalfPi); // and -omega side
        float horizonCos0 = lowCos0, horizonCos1 = lowCos1;
        for (int j = 0; j < s.steps; ++j) {
            float stepNoise = fract(noise.y + float(slice + j * s.samples) * kGolden);
            float t = (float(j) + stepNoise) / float(s.steps);
            t = t * t + minS;
            vec2 offset = vec2(floor(omega.x * t * radiusPx + 0.5f),
                               floor(omega.y * t * radiusPx + 0.5f));
            float offsetLength = length(offset);
            int lod = 0;
            if (s.depthMips != 0 && offsetLength > 0.0f)
                lod = int(clamp(floor(log2(offsetLength) - 3.3f), 0.0f, 4.0f));
            vec2 q0 = pixel + offset, q1 = pixel - offset;
            float z0 = ssaoFetchDepth(src, q0, lod), z1 = ssaoFetchDepth(src, q1, lod);
            if (lod > 0) { // a MIP texel's depth belongs at its block's centre, not at q
                float block = float(1 << lod);
                q0 = (floor(q0 / block) + 0.5f) * block;
                q1 = (floor(q1 / block) + 0.5f) * block;
            }
            vec3 d0 = ssaoViewPosition(cam, q0, z0) - P;
            vec3 d1 = ssaoViewPosition(cam, q1, z1) - P;
            float l0 = max(length(d0), 1e-12f), l1 = max(length(d1), 1e-12f);
            float w0 = clamp(l0 * falloffMul + falloffAdd, 0.0f, 1.0f);
            float w1 = clamp(l1 * falloffMul + falloffAdd, 0.0f, 1.0f);
            // A sample on or under the tangent plane cannot raise the horizon. Without this
            // test it could: the offsets are whole pixels, so a sample lies a little off the
            // slice plane, and on a surface seen at a slant an off-slice point of the surface
            // itself makes a smaller angle with V than the slice's tangent horizon (measured:
            // an open floor at 0.995 on average, 0.92 near its horizon).
            w0 = dot(d0, n) > 1e-4f * l0 ? w0 : 0.0f;
            w1 = dot(d1, n) > 1e-4f * l1 ? w1 : 0.0f;
            float c0 = mix(lowCos0, dot(d0, V) / l0, w0);
            float c1 = mix(lowCos1, dot(d1, V) / l1, w1);
            horizonCos0 = c0 > horizonCos0 ? c0 : mix(horizonCos0, c0, s.thickness);
            horizonCos1 = c1 > horizonCos1 ? c1 : mix(horizonCos1, c1, s.thickness);
        }
        // Horizon angles, clamped to the hemisphere of the projected normal.
        float h0 = acos(clamp(horizonCos0, -1.0f, 1.0f));
        float h1 = -acos(clamp(horizonCos1, -1.0f, 1.0f));
        h0 = gamma + clamp(h0 - gamma, -kSsaoHalfPi, kSsaoHalfPi);
        h1 = gamma + clamp(h1 - gamma, -kSsaoHalfPi, kSsaoHalfPi);
        visibility += projectedLength * (gtaoArc(h0, gamma) + gtaoArc(h1, gamma));
        // The same slice with nothing above the tangent plane (h = gamma +- pi/2).
        openness += projectedLength * (cos(gamma) + gamma * sin(gamma));
        // Bent normal: the cosine-weighted mean direction of the visible arc, in the slice
        // frame (ortho, V) (XeGTAO's closed form).
        float t0 = (6.0f * sin(h0 - gamma) - sin(3.0f * h0 - gamma) + 6.0f * sin(h1 - gamma) -
                    sin(3.0f * h1 - gamma) + 16.0f * sin(gamma) -
                    3.0f * (sin(h0 + gamma) + sin(h1 + gamma))) /
                   12.0f;
        float t1 = (-cos(3.0f * h0 - gamma) - cos(3.0f * h1 - gamma) + 8.0f * cos(gamma) -
                    3.0f * (cos(h0 + gamma) + cos(h1 + gamma))) /
                   12.0f;
        bent += projectedLength * (ortho * t0 + V * t1);
    }
    // A ratio estimator: the slices' visibility over what the same slices give an open
    // surface. Over all slice angles the open value integrates to exactly 1, but one slice
    // gives 0.26 .. 1.52 on a surface seen at 75 degrees, so a few slices would scatter an
    // open floor around 1 and the clamp would darken it; the ratio is 1 for any count, and
    // tends to the plain mean as slices are added.
    result.visibility = openness > 1e-6f ? clamp(visibility / openness, 0.0f, 1.0f) : 1.0f;
    float lb = length(bent);
    result.bent = lb > 1e-6f ? bent / lb : n;
    return result;
}

// One pixel: the method's accessibility averaged over `iterations` noise patterns (frames
// frame .. frame + iterations - 1 of the noise; 1 is the real-time case, more the
// converged still mode), with GTAO's bent normal (the others return n). x: accessibility,
// yzw: bent normal. `method`: 0 crytek, 1 hemisphere, 2 hbao, 3 gtao.
CHIARO_CONST int kSsaoCrytek = 0;
CHIARO_CONST int kSsaoHemisphere = 1;
CHIARO_CONST int kSsaoHbao = 2;
CHIARO_CONST int kSsaoGtao = 3;

CHIARO_FN vec4 ssaoEstimate(int method, SsaoDepthSource src, SsaoCamera cam, SsaoSettings s,
                            vec2 pixel, float depth, vec3 n, int noiseKind, uvec2 noiseTexel,
                            vec2 blue, int frame, int iterations) {
    vec3 P = ssaoViewPosition(cam, pixel, depth);
    float ao = 0.0f;
    vec3 bent = vec3(0.0f, 0.0f, 0.0f);
    for (int k = 0; k < iterations; ++k) {
        vec2 noise = ssaoNoise(noiseKind, noiseTexel, blue, frame + k);
        if (method == kSsaoCrytek) {
            ao += crytekAo(src, cam, s, P, noise);
        } else if (method == kSsaoHemisphere) {
            ao += hemisphereAo(src, cam, s, P, n, noise);
        } else if (method == kSsaoHbao) {
            ao += hbaoAo(src, cam, s, pixel, P, n, noise);
        } else {
            GtaoResult g = gtaoAo(src, cam, s, pixel, P, n, noise);
            ao += g.visibility;
            bent += g.bent;
        }
    }
    float lb = length(bent);
    return vec4(ao / float(iterations), lb > 1e-6f ? bent / lb : n);
}

#endif
