// Surfel splatting (common/surfel.glsl): one instance per surfel, four vertices of a square
// in the surfel's plane that bounds its disk and the low-pass filter's, in view space; the
// fragment shader intersects each pixel's ray with the disk.
#include "common/surfel.glsl"

struct SurfelData {
    vec4 positionRadius;
    vec4 normal;
    vec4 albedo;
};
layout(std430, binding = 1) readonly buffer Surfels { SurfelData uSurfels[]; };

uniform mat4 uView;
uniform mat4 uProjection;
uniform vec2 uViewport; // pixels

out vec3 vViewPosition;
flat out vec3 vCentre;
flat out vec3 vNormal;
flat out float vRadius;
flat out vec3 vAlbedo;
flat out vec2 vCentrePixel;

void main() {
    SurfelData s = uSurfels[gl_InstanceID];
    vec3 c = (uView * vec4(s.positionRadius.xyz, 1.0f)).xyz;
    vec3 n = normalize(mat3(uView) * s.normal.xyz);
    vec3 t = normalize(cross(n, abs(n.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0)));
    vec3 b = cross(n, t);
    vec2 corner = vec2((gl_VertexID & 1) != 0 ? 1.0f : -1.0f, (gl_VertexID & 2) != 0 ? 1.0f : -1.0f);
    float r = s.positionRadius.w;
    // Wide enough for the screen-space low-pass filter's disk too (common/surfel.glsl).
    float facing = dot(n, normalize(c));
    float side = surfelHalfSide(r, max(-c.z, 1e-6f), facing, 2.0f / (uProjection[1][1] * uViewport.y));
    vec3 p = c + (corner.x * t + corner.y * b) * side;
    vec4 cc = uProjection * vec4(c, 1.0f);
    vCentrePixel = (cc.xy / cc.w * 0.5f + 0.5f) * uViewport;
    vViewPosition = p;
    vCentre = c;
    vNormal = n;
    vRadius = r;
    vAlbedo = s.albedo.rgb;
    gl_Position = uProjection * vec4(p, 1.0f);
}
