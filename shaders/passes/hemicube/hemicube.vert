// Hemicube AO, the gathering pass: instance k draws the mesh into face k % 5 of point k / 5
// of the batch, through that face's view-projection, squeezed into the face's tile of the
// atlas (a scale and offset in clip space) and clipped to it by the frustum's four sides
// (gl_ClipDistance), so that thousands of hemicubes share one framebuffer and one draw.
layout(location = 0) in vec3 aPosition;

struct HemicubeView {
    mat4 viewProjection;
    vec4 tile; // xy: scale of clip x and y into the atlas; zw: the tile centre in atlas NDC
    vec4 eye;  // xyz: the hemicube's centre (world)
};
layout(std430, binding = 0) readonly buffer Views { HemicubeView uViews[]; };

out vec3 vFromEye;
out float gl_ClipDistance[4];

void main() {
    HemicubeView v = uViews[gl_InstanceID];
    vec4 c = v.viewProjection * vec4(aPosition, 1.0f);
    gl_ClipDistance[0] = c.w + c.x;
    gl_ClipDistance[1] = c.w - c.x;
    gl_ClipDistance[2] = c.w + c.y;
    gl_ClipDistance[3] = c.w - c.y;
    vFromEye = aPosition - v.eye.xyz;
    gl_Position = vec4(c.xy * v.tile.xy + c.w * v.tile.zw, c.z, c.w);
}
