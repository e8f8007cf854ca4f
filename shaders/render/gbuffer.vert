// G-buffer geometry pass: world-space vertices to clip space; normals to view space.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
uniform mat3 uNormalToView; // inverse-transpose of mat3(uView * uModel)

out vec3 vNormal;
out vec2 vUv;

void main() {
    vNormal = uNormalToView * aNormal;
    vUv = aUv;
    gl_Position = uProjection * (uView * (uModel * vec4(aPosition, 1.0f)));
}
