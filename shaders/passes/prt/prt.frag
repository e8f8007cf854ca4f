// The interpolated PRT radiance (cd/m²); alpha 1 marks covered pixels for the compositing.
in vec3 vRadiance;
layout(location = 0) out vec4 oColor;

void main() {
    oColor = vec4(vRadiance, 1.0f);
}
