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

// The exact form factor of a triangle (a, b, c) seen from the point p of normal n, unoccluded
// (Hoberock & Jia 2007's leaves, GPU Gems 3 ch. 12): the part of it above p's tangent plane
// (the triangle clipped there, at most 4 vertices), then Lambert's polygon formula
// F = (1/2π) |Σ_i θ_i n·ĝ_i|, θ_i the angle between the directions to consecutive corners
// and ĝ_i the normal of the plane they span. A triangle touching p (p a corner, or within a
// thousandth of its size of one) gives 0: at p it lies in the tangent plane.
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
    float sum = 0.0f;
    for (int i = 0; i < m; ++i) {
        int j = i + 1 == m ? 0 : i + 1;
        if (dot(poly[i], poly[i]) <= 1e-14f || dot(poly[j], poly[j]) <= 1e-14f) continue;
        vec3 ri = normalize(poly[i]), rj = normalize(poly[j]);
        vec3 g = cross(ri, rj);
        float len = length(g);
        if (len > 1e-7f) sum += atan(len, dot(ri, rj)) * dot(n, g) / len;
    }
    return abs(sum) * 0.159154943f; // 1 / 2π
}

// A triangle leaf seen from a point on the surface (a pixel of the G-buffer): the triangles
// the point lies in front of, their exact form factor; those it lies behind or in the plane
// of (within `tolerance`: its own triangle, whose polygon formula would count the half plane
// around the point as 1/2, and float noise on coplanar neighbours) cast nothing.
CHIARO_FN float triangleOcclusion(vec3 p, vec3 n, vec3 a, vec3 b, vec3 c, vec3 faceNormal,
                                  float tolerance) {
    if (dot(faceNormal, p - a) <= tolerance) return 0.0f;
    return triangleFormFactor(p, n, a, b, c);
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

// The result of passes >= 2 from the last two (chiaro/ao/disks.h's DiskCombine, in order):
// 0 their mean, 1 0.6 last + 0.4 previous (GPU Gems 2's demo), 2 the weighted minimum
// 0.7 min + 0.3 max (Hoberock & Jia).
CHIARO_FN float diskCombine(int mode, float previous, float last) {
    if (mode == 1) return 0.6f * last + 0.4f * previous;
    if (mode == 2) return 0.7f * min(last, previous) + 0.3f * max(last, previous);
    return 0.5f * (last + previous);
}

#endif
