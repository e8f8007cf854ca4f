// Colour conventions shared by C++ (through chiaro/core/glsl.h) and GLSL.
// Linear RGB with Rec.709 / sRGB primaries, D65 white.
#ifndef CHIARO_COLOR_GLSL
#define CHIARO_COLOR_GLSL

// Rec.709 luminance weights (ITU-R BT.709-6, rounded as the standard prints them).
CHIARO_CONST vec3 kRec709Luma = vec3(0.2126f, 0.7152f, 0.0722f);

CHIARO_FN float luminance(vec3 rgb) { return dot(rgb, kRec709Luma); }

// sRGB OETF (IEC 61966-2-1): linear display value in [0,1] -> encoded value.
// The linear toe below 0.0031308 matters: a bare 2.2 gamma crushes the darkest codes.
CHIARO_FN float srgbOetf(float x) {
    return x <= 0.0031308f ? 12.92f * x : 1.055f * pow(x, 1.0f / 2.4f) - 0.055f;
}
// Inverse: encoded sRGB value -> linear.
CHIARO_FN float srgbEotf(float v) {
    return v <= 0.04045f ? v / 12.92f : pow((v + 0.055f) / 1.055f, 2.4f);
}
CHIARO_FN vec3 srgbOetf(vec3 c) { return vec3(srgbOetf(c.x), srgbOetf(c.y), srgbOetf(c.z)); }
CHIARO_FN vec3 srgbEotf(vec3 c) { return vec3(srgbEotf(c.x), srgbEotf(c.y), srgbEotf(c.z)); }

// Linear Rec.709 RGB <-> CIE XYZ (D65). glm and GLSL both build mat3 from columns.
CHIARO_CONST mat3 kRec709ToXyz = mat3(0.4124564f, 0.2126729f, 0.0193339f,  // column R
                                      0.3575761f, 0.7151522f, 0.1191920f,  // column G
                                      0.1804375f, 0.0721750f, 0.9503041f); // column B
CHIARO_CONST mat3 kXyzToRec709 = mat3(3.2404542f, -0.9692660f, 0.0556434f,
                                      -1.5371385f, 1.8760108f, -0.2040259f,
                                      -0.4985314f, 0.0415560f, 1.0572252f);
CHIARO_FN vec3 rec709ToXyz(vec3 rgb) { return kRec709ToXyz * rgb; }
CHIARO_FN vec3 xyzToRec709(vec3 xyz) { return kXyzToRec709 * xyz; }

#endif
