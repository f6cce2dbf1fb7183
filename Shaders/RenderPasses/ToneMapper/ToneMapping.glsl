// Tone-mapping math shared by the ToneMapper's stages. Colors are linear Rec.709 (the renderer's
// working space); every function here expects finite, non-negative input.
#ifndef TONE_MAPPING_GLSL
#define TONE_MAPPING_GLSL

// Rec. ITU-R BT.709 luminance weights. They sum to 1, so luminance() of a finite color never
// overflows.
const vec3 kLuminanceWeights = vec3(0.2126, 0.7152, 0.0722);

// Auto exposure (Reinhard et al. 2002, "Photographic Tone Reproduction for Digital Images",
// eq. 1): the log-average luminance exp(mean(log(delta + L))) is mapped to the key value 0.18
// ("middle grey"); delta keeps black pixels from sending the log to -inf.
const float kAutoExposureKey = 0.18;
const float kLogLuminanceDelta = 1.0e-4;

// Scaled colors are limited to the half-float range before the operator: (2.51 x^2) in the ACES
// fit overflows to inf/inf = NaN for x near 1e19, and no display value depends on anything
// brighter (every operator but Linear is within 0.01% of its asymptote there).
const float kMaxScaledRadiance = 65504.0;

float luminance(vec3 color) { return dot(color, kLuminanceWeights); }

// Reinhard et al. 2002, eq. 3, applied to luminance and carried to the color by the ratio, so
// hue and saturation are kept (Falcor's ToneMapper does the same): c * (L/(1+L)) / L = c/(1+L).
vec3 toneMapReinhard(vec3 color) { return color / (1.0 + luminance(color)); }

// Narkowicz 2015, "ACES Filmic Tone Mapping Curve": a rational fit of the ACES RRT+ODT. The fit
// was made to pre-exposed values; the 0.6 restores the original ACES exposure (as in the post
// and in Falcor's ToneMapper).
vec3 toneMapAces(vec3 color) {
    const float a = 2.51, b = 0.03, c = 2.43, d = 0.59, e = 0.14;
    const vec3 x = color * 0.6;
    return (x * (a * x + b)) / (x * (c * x + d) + e);
}

// IEC 61966-2-1 sRGB encoding (the piecewise curve, not a 2.2 power).
vec3 linearToSrgb(vec3 color) {
    const vec3 low = 12.92 * color;
    const vec3 high = 1.055 * pow(color, vec3(1.0 / 2.4)) - 0.055;
    return mix(low, high, greaterThan(color, vec3(0.0031308)));
}

bool isFinite(vec3 v) { return !any(isnan(v)) && !any(isinf(v)); }

#endif
