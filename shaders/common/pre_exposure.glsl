// The pre-exposure of the renderer's HDR target (chiaro::render::HdrTarget), shared by the GPU
// (pre_expose.comp, every frame from the previous frame's buffers) and the CPU (a camera
// cut, which settles it from read-back values).
//   - Wide-range storages (RGBE8, LogLuv32, RGB9E5, R11G11B10F): the exposure, so that the
//     adapted luminance is stored at the key (0.18), as Frostbite and Unreal pre-expose.
//   - Fixed-range storages (RGBM: 0..range, RGBD: 0..255, LogLuv24: 2^-12..2^4) hold a window
//     of values (`top` their largest, `floor` where they stop holding values: RGBM's and
//     RGBD's rounding error reaches 20% there, LogLuv24 is black below it). The window is
//     fitted to the frame's highlights — its high percentile (99th by default) stored at a
//     quarter of the top — unless that would lose the darks the display shows: the adapted
//     luminance / 64 (6 stops below middle grey, about code 9 of an 8-bit sRGB display) is
//     kept at or above the floor, and highlights past the window then clip.
// A frame whose high percentile came near the top may have been clipped (the percentile is
// read from a histogram bin, and RGBM/RGBD clip each channel on its own, so a clipped colour
// has less luminance than the top), and its measurement is then only a lower bound: the fit
// drops by kPreExposureClipStep at once. The steady state stores the percentile at a
// quarter of the top, so only a frame 2.8× brighter than the last comes near it.
// A result that is not finite and positive (buffers not yet written) keeps `previous`.
#ifndef CHIARO_PRE_EXPOSURE_GLSL
#define CHIARO_PRE_EXPOSURE_GLSL

CHIARO_CONST float kPreExposureHeadroom = 4.0f;
CHIARO_CONST float kPreExposureClipStep = 256.0f; // 8 stops
CHIARO_CONST float kPreExposureDarks = 64.0f;     // the darks kept: adapted / 64
CHIARO_CONST float kPreExposureNearTop = 0.7f;    // the high percentile × P this near the top

// `exposure` and `adapted`: the adaptation's (key / adapted luminance, cd/m²); `high`: the
// frame's high percentile of luminance (cd/m²); `previous`: the pre-exposure that frame was
// stored with; `top` and `floor`: the fixed-range storage's window, 0 for the wide ones.
CHIARO_FN float nextPreExposure(float exposure, float adapted, float high, float previous,
                                float top, float floor) {
    float next = exposure;
    if (top > 0.0f) {
        float fit = previous; // a black frame says nothing
        if (high > 0.0f)
            fit = high * previous >= kPreExposureNearTop * top
                      ? previous / kPreExposureClipStep
                      : top / (kPreExposureHeadroom * high);
        float darks = adapted > 0.0f ? kPreExposureDarks * floor / adapted : 0.0f;
        next = max(fit, darks);
    }
    return next > 0.0f && next < 3.0e38f ? next : previous; // NaN fails both
}

#endif
