// The distance to the nearest surface a hemicube texel sees, negative for a back face
// (common/hemicube.glsl's convention; the depth test keeps the nearest).
in vec3 vFromEye;
layout(location = 0) out float oDistance;

void main() {
    float d = length(vFromEye);
    oDistance = gl_FrontFacing ? d : -d;
}
