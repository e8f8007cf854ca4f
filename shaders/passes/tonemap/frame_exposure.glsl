// The frame's exposure for the tone-mapping passes, once per work-group: the block's frame
// luminance, or the GPU's measurement and adaptation buffers (tmOutput.frameSource). The
// including shader declares the ToneMapBlock and includes common/luminance_layout.glsl.
shared GlobalExposure sExposure;
shared float sAdapted;     // the frame's adaptation luminance, in its units
shared float sAdaptedNits; // the same in cd/m², for the blue shift

// Call in uniform control flow, before any invocation returns.
GlobalExposure frameExposure() {
    if (gl_LocalInvocationIndex == 0u) {
        FrameLuminance f = frame;
        // The buffers are read only in that mode (they may be unbound otherwise).
        if (tmOutput.frameSource == kFrameFromBuffers) {
            f.adapted = adaptedLuminance;
            f.low = lowLuminance;
            f.high = highLuminance;
            f.maxLuminance = maxLuminance;
        }
        sExposure = exposureScale(curve, f);
        sAdapted = f.adapted > 0.0f ? f.adapted : 1.0f; // as exposureScale takes it
        sAdaptedNits = f.adapted * curve.nitsPerUnit;
    }
    barrier();
    return sExposure;
}
