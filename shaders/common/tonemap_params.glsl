// The tone-mapping pass's parameter block (shaders/passes/tonemap/global_tonemap.comp),
// shared with its C++ side (chiaro/render/passes/tonemap/tonemap_pass.h), uploaded as one
// std140 uniform buffer:
//     ToneMapBlock { GlobalCurve curve; FrameLuminance frame; ToneMapOutput output; }
// (GlobalCurve and FrameLuminance: common/global_tone_map.glsl). Scalars only, so the C++
// mirror with each struct aligned to 16 bytes has the same offsets (a test asks the driver).
#ifndef CHIARO_TONEMAP_PARAMS_GLSL
#define CHIARO_TONEMAP_PARAMS_GLSL

CHIARO_CONST int kFrameFromBlock = 0;   // `frame` of the block (tests, still images)
CHIARO_CONST int kFrameFromBuffers = 1; // the GPU's luminance and adaptation buffers

// The display signal written to the output (kSignal*): linear or sRGB into RGBA8, or an HDR
// display's PQ or HLG (common/hdr_display.glsl, BT.2020, display value 1 = peakNits) into
// RGBA16.
CHIARO_CONST int kSignalLinear = 0;
CHIARO_CONST int kSignalSrgb = 1;
CHIARO_CONST int kSignalPq = 2;
CHIARO_CONST int kSignalHlg = 3;

struct ToneMapOutput {
    int signal;      // kSignal*
    int dither;      // kDither* of common/dither.glsl
    int frameSource; // kFrameFrom*
    int blueShift;   // 1: blue shift of night vision (common/blue_shift.glsl) before the curve
    float peakNits;  // cd/m² of display value 1, for kSignalPq and kSignalHlg
    float codeStep;  // one code of the output (1/255 or 1/65535), for the dither
    int pad0, pad1;
};

#endif
