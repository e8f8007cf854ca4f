// The hemicube (Cohen & Greenberg 1985) as an AO gatherer: a unit cube's upper half around
// the point, its top face (z = 1, x and y in [-1, 1]) at res × res texels and four side faces
// (x in [-1, 1] across, z in [0, 1] up from the horizon) at res × res/2. A texel's delta
// form factor, the share of the cosine-weighted hemisphere it sees (texel area ΔA = (2/res)²):
//   top  ΔF = ΔA / (π (x² + y² + 1)²)          (all of them: 0.5541)
//   side ΔF = z ΔA / (π (x² + z² + 1)²)        (each side:   0.1115)
// summing to 1 as res grows. Shared by the GPU reduction and its CPU reference.
#ifndef CHIARO_HEMICUBE_GLSL
#define CHIARO_HEMICUBE_GLSL

// `face` 0 is the top, 1..4 the sides; texel (i, j), j counted up from the face's bottom row
// (a side's bottom row is at the horizon).
CHIARO_FN float hemicubeTexelWeight(int face, int i, int j, int res) {
    const float h = 2.0f / float(res);
    const float x = -1.0f + (float(i) + 0.5f) * h;
    const float y = face == 0 ? -1.0f + (float(j) + 0.5f) * h : (float(j) + 0.5f) * h;
    const float d = x * x + y * y + 1.0f;
    const float lambert = face == 0 ? 1.0f : y; // a side's texel leans by z towards the normal
    return lambert * h * h / (3.14159265f * d * d);
}

// Texels of one point's block in the atlas: the top (res × res) at (0, 0), sides 1 and 2
// (res × res/2 each) stacked at (res, 0) and (res, res/2), sides 3 and 4 at (2 res, 0) and
// (2 res, res/2): 3 res × res in all. Block texel k (0 .. 3 res² − 1) → its face, (i, j) on
// the face, and its (x, y) in the block.
struct HemicubeTexel {
    int face;
    int i;
    int j;
    ivec2 block;
};
CHIARO_FN HemicubeTexel hemicubeTexel(int k, int res) {
    HemicubeTexel t;
    if (k < res * res) {
        t.face = 0;
        t.i = k % res;
        t.j = k / res;
        t.block = ivec2(t.i, t.j);
        return t;
    }
    const int halfRes = res / 2;
    const int r = k - res * res, side = r / (res * halfRes), q = r % (res * halfRes);
    t.face = 1 + side;
    t.i = q % res;
    t.j = q / res;
    t.block = ivec2(res * (1 + side / 2) + t.i, (side % 2) * halfRes + t.j);
    return t;
}

// The unit direction through a texel's centre, in the point's frame (tangent, bitangent,
// normal) = frameAround(n)'s columns, the frame the pass draws with: the top face looks along
// n with t up (so b is to its right); side s = face − 1 looks along t, −t, b, −b with n up.
CHIARO_FN vec3 hemicubeTexelDirection(int face, int i, int j, int res) {
    const float h = 2.0f / float(res);
    const float x = -1.0f + (float(i) + 0.5f) * h;
    const float y = face == 0 ? -1.0f + (float(j) + 0.5f) * h : (float(j) + 0.5f) * h;
    vec3 d = vec3(y, x, 1.0f);                 // top: x along b, y along t
    if (face == 1) d = vec3(1.0f, -x, y);      // along t, right = t × n = −b
    else if (face == 2) d = vec3(-1.0f, x, y); // along −t, right = b
    else if (face == 3) d = vec3(x, 1.0f, y);  // along b, right = t
    else if (face == 4) d = vec3(-x, -1.0f, y); // along −b, right = −t
    return normalize(d);
}

// What a texel holds: the distance to the nearest surface it saw, negative for a back face;
// kHemicubeSky where it saw nothing. Open: nothing, or nothing within the max distance.
CHIARO_CONST float kHemicubeSky = 1e30f;
CHIARO_FN bool hemicubeOpen(float d, float maxDistance) {
    return abs(d) >= kHemicubeSky || abs(d) > maxDistance;
}

#endif
