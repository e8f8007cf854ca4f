// Disk elements for object-space ambient occlusion (Bunnell 2005, GPU Gems 2 ch. 14;
// Hoberock & Jia 2007, GPU Gems 3 ch. 12), shared by the CPU reference (chiaro/ao/disks.h)
// and the GPU pass. An element is a disk: position, unit normal, area A. `v` is the
// vector from the receiver to the emitter (not normalised), `areaOverPi` = A / π.
//
// Elements closer than a thousandth of the emitter's radius are the same point of the
// surface (the copies of a vertex split at a UV seam or a crease) and cast nothing: a disk
// there would cover half the sky.
//
// Convention: an element occludes the receivers its front faces (cos θE = −nE·v̂ > 0), as
// Hoberock & Jia's code does. Bunnell's shader counts the back instead ("shadows are cast
// from the back"); on a closed mesh the two agree to first order, but on an open one (a
// room, a terrain, a crease) only the side a receiver sees is there to block it.
#ifndef CHIARO_DISK_AO_GLSL
#define CHIARO_DISK_AO_GLSL

// GPU Gems 2's shadow term: the solid angle of a disk of radius R = sqrt(A/π) seen on its
// axis from distance d, as a fraction of the hemisphere, 1 − d / sqrt(d² + R²), times the
// emitter's cosine and 4 cos θR clamped to 1 (the book's listing: it keeps elements near
// the receiver's horizon at full weight).
CHIARO_FN float diskShadow(vec3 v, vec3 receiverNormal, vec3 emitterNormal, float areaOverPi) {
    float d2 = dot(v, v);
    if (d2 <= 1e-6f * areaOverPi) return 0.0f; // the receiver's own point
    vec3 dir = v * (1.0f / sqrt(d2));
    float cosE = clamp(-dot(emitterNormal, dir), 0.0f, 1.0f);
    float cosR = clamp(4.0f * dot(receiverNormal, dir), 0.0f, 1.0f);
    return (1.0f - 1.0f / sqrt(areaOverPi / d2 + 1.0f)) * cosE * cosR;
}

// The point-to-disk form factor A cos θE cos θR / (π d² + A) (the radiosity approximation
// GPU Gems 2 ships beside the shadow term): on the axis of a facing disk it is exactly
// R² / (d² + R²), the disk's cosine-weighted share of the hemisphere.
CHIARO_FN float diskFormFactor(vec3 v, vec3 receiverNormal, vec3 emitterNormal,
                               float areaOverPi) {
    float d2 = dot(v, v);
    if (d2 <= 1e-6f * areaOverPi) return 0.0f; // the receiver's own point
    vec3 dir = v * (1.0f / sqrt(d2));
    float cosE = clamp(-dot(emitterNormal, dir), 0.0f, 1.0f);
    float cosR = clamp(dot(receiverNormal, dir), 0.0f, 1.0f);
    return areaOverPi * cosE * cosR / (d2 + areaOverPi);
}

// Indirect light (GPU Gems 2 §14.4): the form factor of an emitter that reflects light, the
// share of its exitance the receiver's irradiance gets: E_R += F ρ_E E_E for an emitter of
// albedo ρ_E lit by E_E (its radiance ρ_E E_E / π over the cosine-weighted solid angle
// π F). With `negativeBack`, an emitter the receiver sees from behind counts negatively
// (cos θE < 0 kept): the chapter's stand-in for the light that element blocks, since the
// disks have no visibility.
CHIARO_FN float diskLightTransfer(vec3 v, vec3 receiverNormal, vec3 emitterNormal,
                                  float areaOverPi, bool negativeBack) {
    float d2 = dot(v, v);
    if (d2 <= 1e-6f * areaOverPi) return 0.0f; // the receiver's own point
    vec3 dir = v * (1.0f / sqrt(d2));
    float cosE = -dot(emitterNormal, dir);
    if (!negativeBack) cosE = max(cosE, 0.0f);
    float cosR = clamp(dot(receiverNormal, dir), 0.0f, 1.0f);
    return areaOverPi * cosE * cosR / (d2 + areaOverPi);
}

// Lambert's formula for a convex polygon of `m` corners `poly` (relative to the receiver, all
// on or above its tangent plane): F = (1/2π) |Σ_i θ_i n·ĝ_i|, θ_i the angle between the
// directions to consecutive corners and ĝ_i the normal of the plane they span. The arrays
// are as small as each caller can make them: GPUs without real local memory (llvmpipe) pay
// for every element.
#define CHIARO_LAMBERT_SUM(poly, m, n, result)                                                   \
    {                                                                                            \
        float sum_ = 0.0f;                                                                       \
        for (int i = 0; i < m; ++i) {                                                            \
            int j = i + 1 == m ? 0 : i + 1;                                                      \
            if (dot(poly[i], poly[i]) <= 1e-14f || dot(poly[j], poly[j]) <= 1e-14f) continue;    \
            vec3 ri = normalize(poly[i]), rj = normalize(poly[j]);                               \
            vec3 g = cross(ri, rj);                                                              \
            float len = length(g);                                                               \
            if (len > 1e-7f) sum_ += atan(len, dot(ri, rj)) * dot(n, g) / len;                   \
        }                                                                                        \
        result = abs(sum_) * 0.159154943f; /* 1 / (2 pi) */                                      \
    }

// The exact form factor of a triangle (a, b, c) seen from the point p of normal n, unoccluded
// (Hoberock & Jia 2007's leaves, GPU Gems 3 ch. 12): the part of it above p's tangent plane
// (the triangle clipped there, at most 4 vertices), then Lambert's polygon formula. A
// triangle touching p (p a corner, or within a thousandth of its size of one) gives 0: at p
// it lies in the tangent plane.
CHIARO_FN float triangleFormFactor(vec3 p, vec3 n, vec3 a, vec3 b, vec3 c) {
    vec3 v[3];
    v[0] = a - p;
    v[1] = b - p;
    v[2] = c - p;
    // A corner within a thousandth of the triangle's size of p is p (a copy of the vertex at
    // a seam): the triangle touches p.
    float touch = 1e-6f * (dot(b - a, b - a) + dot(c - a, c - a));
    float h[3];
    for (int i = 0; i < 3; ++i) {
        if (dot(v[i], v[i]) <= touch) return 0.0f;
        h[i] = dot(n, v[i]);
    }
    vec3 poly[4];
    int m = 0;
    for (int i = 0; i < 3; ++i) {
        int j = i == 2 ? 0 : i + 1;
        if (h[i] >= 0.0f) {
            poly[m] = v[i];
            ++m;
        }
        if ((h[i] >= 0.0f) != (h[j] >= 0.0f)) {
            float t = h[i] / (h[i] - h[j]);
            poly[m] = v[i] + t * (v[j] - v[i]);
            ++m;
        }
    }
    if (m < 3) return 0.0f;
    float f = 0.0f;
    CHIARO_LAMBERT_SUM(poly, m, n, f)
    return f;
}

// The same for the part of the triangle within `maxDistance` of p (the ray tracer's max
// distance: occluders farther away cast nothing), for p in front of the triangle's plane
// (unit normal `faceNormal`) at height h: the plane cuts the sphere of radius D about p in a
// disk of radius sqrt(D² − h²) about p's foot; the triangle is clipped to it (an octagon of
// the disk's area, Sutherland–Hodgman: at most 11 corners), then to p's horizon, then
// Lambert's formula. Where cutting by the centre would make a large wall count whole or not
// at all, this counts the part a ray tracer with that max distance sees.
CHIARO_CONST int kDiskClipped = 11; // 3 corners + one per side of the octagon
CHIARO_FN float triangleFormFactorWithin(vec3 p, vec3 n, vec3 a, vec3 b, vec3 c,
                                         vec3 faceNormal, float maxDistance) {
    vec3 va = a - p, vb = b - p, vc = c - p;
    float h = abs(dot(faceNormal, va)); // p's distance to the plane
    if (h >= maxDistance) return 0.0f;
    // The octagon of the disk's area: apothem r·sqrt(π / (8 tan(π/8))). A triangle within its
    // inscribed circle is not clipped at all (so the result is continuous as a corner moves).
    float apothem = sqrt(maxDistance * maxDistance - h * h) * 0.973683444f;
    float inside2 = h * h + apothem * apothem;
    if (dot(va, va) <= inside2 && dot(vb, vb) <= inside2 && dot(vc, vc) <= inside2)
        return triangleFormFactor(p, n, a, b, c);
    // The plane's 2-D frame about the foot of p.
    vec3 t1 = abs(faceNormal.x) > 0.9f ? vec3(0.0f, 1.0f, 0.0f) : vec3(1.0f, 0.0f, 0.0f);
    t1 = normalize(t1 - faceNormal * dot(faceNormal, t1));
    vec3 t2 = cross(faceNormal, t1);
    vec3 foot = p + faceNormal * dot(faceNormal, va);
    vec2 poly[kDiskClipped];
    poly[0] = vec2(dot(a - foot, t1), dot(a - foot, t2));
    poly[1] = vec2(dot(b - foot, t1), dot(b - foot, t2));
    poly[2] = vec2(dot(c - foot, t1), dot(c - foot, t2));
    int m = 3;
    // The octagon's sides' outward normals turn by 45° (u rotated in place).
    vec2 u = vec2(1.0f, 0.0f);
    for (int k = 0; k < 8 && m >= 3; ++k) {
        vec2 clipped[kDiskClipped];
        int q = 0;
        for (int i = 0; i < m; ++i) {
            int j = i + 1 == m ? 0 : i + 1;
            float si = apothem - dot(u, poly[i]), sj = apothem - dot(u, poly[j]);
            if (si >= 0.0f && q < kDiskClipped) {
                clipped[q] = poly[i];
                ++q;
            }
            if ((si >= 0.0f) != (sj >= 0.0f) && q < kDiskClipped) {
                clipped[q] = poly[i] + (si / (si - sj)) * (poly[j] - poly[i]);
                ++q;
            }
        }
        m = q;
        for (int i = 0; i < m; ++i) poly[i] = clipped[i];
        u = vec2(u.x - u.y, u.x + u.y) * 0.707106781f;
    }
    if (m < 3) return 0.0f;
    // Back to 3-D relative to p, clipped to p's horizon (one corner more at most).
    vec3 lifted[kDiskClipped + 1];
    int count = 0;
    vec3 base = foot - p;
    for (int i = 0; i < m; ++i) {
        int j = i + 1 == m ? 0 : i + 1;
        vec3 vi = base + poly[i].x * t1 + poly[i].y * t2;
        vec3 vj = base + poly[j].x * t1 + poly[j].y * t2;
        float hi = dot(n, vi), hj = dot(n, vj);
        if (hi >= 0.0f && count <= kDiskClipped) {
            lifted[count] = vi;
            ++count;
        }
        if ((hi >= 0.0f) != (hj >= 0.0f) && count <= kDiskClipped) {
            lifted[count] = vi + (hi / (hi - hj)) * (vj - vi);
            ++count;
        }
    }
    if (count < 3) return 0.0f;
    float f = 0.0f;
    CHIARO_LAMBERT_SUM(lifted, count, n, f)
    return f;
}

// A triangle leaf seen from a point on the surface (a pixel of the G-buffer): the triangles
// the point lies in front of, their exact form factor; those it lies behind or in the plane
// of (within `tolerance`: its own triangle, whose polygon formula would count the half plane
// around the point as 1/2, and float noise on coplanar neighbours) cast nothing.
CHIARO_FN float triangleOcclusion(vec3 p, vec3 n, vec3 a, vec3 b, vec3 c, vec3 faceNormal,
                                  float tolerance, float maxDistance) {
    if (dot(faceNormal, p - a) <= tolerance) return 0.0f;
    return triangleFormFactorWithin(p, n, a, b, c, faceNormal, maxDistance);
}

// The tree's level of detail (chiaro/ao/disk_tree_walk.h on the CPU, disk_tree_walk.glsl on
// the GPU): how much of a parent at distance d stands for its subtree: 1 from ε of its radii
// sqrt(A/π) on, 0 nearer (its children are visited instead), a ramp within ±blendZone of that
// distance (Hoberock & Jia: no popping as a receiver crosses it). A node holding the receiver
// (d within the bound of its centres) is always opened.
CHIARO_FN float diskParentShare(float d, float boundRadius, float areaOverPi, float epsilon,
                                float blendZone) {
    if (d <= boundRadius) return 0.0f;
    float far = epsilon * sqrt(areaOverPi);
    if (d >= far * (1.0f + blendZone)) return 1.0f;
    if (d > far * (1.0f - blendZone)) return (d - far * (1.0f - blendZone)) / (2.0f * blendZone * far);
    return 0.0f;
}

// The tree walks' stack (disk_tree_walk.glsl and chiaro/ao/disk_tree_walk.h): a median-split
// tree of n elements is log2(n) + 1 deep, and a walk holds at most depth + 1 entries.
CHIARO_CONST int kDiskTreeStack = 64;

// The result of passes >= 2 from the last two (chiaro/ao/disks.h's DiskCombine, in order):
// 0 their mean, 1 0.6 last + 0.4 previous (GPU Gems 2's demo), 2 the weighted minimum
// 0.7 min + 0.3 max (Hoberock & Jia).
CHIARO_FN float diskCombine(int mode, float previous, float last) {
    if (mode == 1) return 0.6f * last + 0.4f * previous;
    if (mode == 2) return 0.7f * min(last, previous) + 0.3f * max(last, previous);
    return 0.5f * (last + previous);
}

#endif
