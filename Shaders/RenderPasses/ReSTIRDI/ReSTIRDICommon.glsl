#ifndef VISCACHE_RESTIRDI_COMMON_GLSL
#define VISCACHE_RESTIRDI_COMMON_GLSL
// Shared by the ReSTIR DI stages: parameters, the shading point from the G-buffer, light
// samples, the RIS target function p̂, BRDF sampling, shadow rays and ray counting.
//
// Measure. A light sample y is (light index, point on the light). Every pdf and every W is
// expressed in AREA measure on emissive triangles and in the counting measure for punctual
// lights (a point/spot/directional light is a single point of the domain). Area measure does
// not depend on the shading point, so a W computed at one pixel stays valid when another pixel
// of the same frame reuses the sample (Bitterli et al. 2020, §4: reuse needs no Jacobian in
// this measure), and so does a W from last frame while the emitter moves rigidly. An animated
// scale changes a triangle's area: temporal reuse then converts the history's W and its target
// with the area ratio (shiftJacobian). Accordingly the integrand is f(y) = BRDF·cos·Le·G·V with
// G = cos θ_light / d² (for punctual lights: BRDF·cos·I·falloff/d²), and p̂(y) = luminance of f
// without V.
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "Scene/Lights.glsl"
#include "Scene/LightSampling.glsl"
#include "Common/BRDF.glsl"
#include "Common/Random.glsl"
#include "RenderPasses/ReSTIRDI/Reservoir.glsl"

#ifndef is_valid_gMotionVector
#define is_valid_gMotionVector 0
#endif
#ifndef is_valid_gShadowRays
#define is_valid_gShadowRays 0
#endif

#include "RenderPasses/ReSTIRDI/Constants.glsl" // bias corrections, counter slots

// Random streams: each stage draws its own numbers.
const uint kStreamInitial = 0x52490001u;
const uint kStreamTemporal = 0x52490002u;
const uint kStreamSpatial = 0x52490003u;

layout(local_size_x = 8, local_size_y = 8) in;

#ifndef RESTIRDI_OPTION_UNIFORMS
#error RESTIRDI_OPTION_UNIFORMS: the pass declares its options' uniforms (ReSTIRDIOptions.h)
#endif
layout(std140) uniform ReSTIRDIParams {
    // Set by the pass each frame:
    uvec2 gFrameDim;
    uint gFrameIndex;
    uint gHistoryValid;
    uint gSpatialIteration; // which of the frame's spatial passes this is (spatialIterations)
    vec4 gNeeGridOrigin;    // visibility NEE++: xyz the low corner of its voxel grid (the scene's bounds), w voxels per axis
    vec4 gNeeGridScale;     // ... xyz voxels per world unit along each axis
    // The options' uniforms, g<Name> of each option ReSTIRDIOptions.h gives a uniform (gSeed,
    // gInitialLightSamples, gBiasCorrection, gSpatialRadius, ...), declared by the pass:
    RESTIRDI_OPTION_UNIFORMS
};

layout(std430) buffer ReSTIRDICounters { uint64_t gRayCounts[kCounterCount]; };

#if is_valid_gShadowRays
layout(r32ui) uniform uimage2D gShadowRays;
#endif

/// Adds `n` to counter `slot` with one atomic per subgroup (lavapipe's contended atomics on one
/// word are slow: docs/DESIGN.md, "Concurrency and pressure"). Call from uniform control flow.
void countEvents(uint slot, uint n) {
    uint sum = subgroupAdd(n);
    if (subgroupElect() && sum > 0u) atomicAdd(gRayCounts[slot], uint64_t(sum));
}

/// NaN and Inf values this invocation met and replaced by zero. The stages never write a
/// non-finite pixel, so a finite image proves nothing about them: this count (statistic
/// "nonFiniteValues") is what a test asserts to be zero.
uint gNonFiniteValues = 0u;

/// `c` where it is finite, else zero, counted.
vec3 finiteOrZero(vec3 c) {
    if (isFiniteVec(c)) return c;
    ++gNonFiniteValues;
    return vec3(0.0);
}
float finiteOrZero(float x) {
    if (!(isnan(x) || isinf(x))) return x;
    ++gNonFiniteValues;
    return 0.0;
}

/// Adds this lane's rays to the stage's counter and to the pixel's shadowRays texel. Call from
/// uniform control flow. `firstStage`: the pixel's count starts here this frame.
void countRays(uint slot, uint rays, ivec2 pixel, bool inside, bool firstStage) {
#if is_valid_gShadowRays
    if (inside) {
        uint previous = firstStage ? 0u : imageLoad(gShadowRays, pixel).x;
        imageStore(gShadowRays, pixel, uvec4(previous + (slot == kCounterBrdfRays ? 0u : rays)));
    }
#endif
    countEvents(slot, rays);
}

// ---- The shading point ------------------------------------------------------------------------

struct Surface {
    vec3 posW;
    vec3 N;        // shading normal, facing the viewer
    vec3 Ng;       // geometric normal, facing the viewer
    vec3 V;        // toward the viewer
    SurfaceMaterial mtl;
    float linearZ; // depth along the camera's forward axis
    bool valid;    // a surface was hit
};

float linearDepth(vec3 posW) {
    return dot(posW - gSceneConstants.camera.positionW.xyz, gSceneConstants.camera.forwardW.xyz);
}

/// Depth within gDepthThreshold (relative) and normals within gNormalThreshold (cosine): the
/// similarity test of Falcor's RTXDIPass / the RTXDI SDK for reusing a neighbour's reservoir.
bool similarSurfaces(Surface a, Surface b) {
    return a.valid && b.valid && abs(a.linearZ - b.linearZ) <= gDepthThreshold * max(a.linearZ, 1e-20) &&
           dot(a.N, b.N) >= gNormalThreshold;
}

// ---- Light samples ----------------------------------------------------------------------------

/// A light sample seen from a shading point.
struct LightPoint {
    vec3 dir;          // unit, toward the light
    float distance;    // FLT_MAX for directional lights
    vec3 radianceG;    // Le·G for triangles, I·falloff/d² (or E) for punctual lights
    float pointPdf;    // pdf of the point within its light: 1/A (area), 1 (punctual)
    float cosLight;    // |cos θ| at the light (1 for punctual lights)
    vec3 normal;       // unit normal of the emitter at the point (0 for punctual lights)
    bool isArea;
    bool valid;
};

LightPoint invalidLightPoint() {
    LightPoint lp;
    lp.valid = false;
    lp.isArea = false;
    lp.dir = vec3(0.0, 0.0, 1.0);
    lp.distance = 0.0;
    lp.radianceG = vec3(0.0);
    lp.pointPdf = 0.0;
    lp.cosLight = 0.0;
    lp.normal = vec3(0.0);
    return lp;
}

/// Light sample (light, uv) seen from posW; `light` is the sample's light as some frame placed it.
LightPoint evalLightPointOf(LightData light, vec2 uv, vec3 posW) {
    LightPoint lp = invalidLightPoint();
    // sampleLight() maps uv to the same point every time: it is the sample's parameterization.
    LightSample ls = sampleLight(light, posW, uv);
    if (!ls.valid) return lp;
    lp.dir = ls.dir;
    lp.distance = ls.distance;
    lp.normal = ls.normal;
    lp.valid = true;
    if (lightType(light) == kLightTriangle) {
        vec3 c = cross(light.p1.xyz - light.p0.xyz, light.p2.xyz - light.p0.xyz);
        float area = 0.5 * length(c);
        if (!(area > 0.0)) {
            lp.valid = false;
            return lp;
        }
        lp.isArea = true;
        // ls.Li = Le·cos θ_light·A/d² (solid-angle estimate of a uniform area sample): / A gives Le·G.
        lp.radianceG = ls.Li / area;
        lp.pointPdf = 1.0 / area;
        lp.cosLight = abs(dot(c / (2.0 * area), ls.dir));
    } else {
        lp.radianceG = ls.Li;
        lp.pointPdf = 1.0;
        lp.cosLight = 1.0;
    }
    return lp;
}

/// Light sample (lightIndex, uv) in this frame's scene; invalid for an index past the lights.
LightPoint evalLightPoint(uint lightIndex, vec2 uv, vec3 posW) {
    return lightIndex < gSceneConstants.lightCount ? evalLightPointOf(gLights[lightIndex], uv, posW) : invalidLightPoint();
}

#ifdef SCENE_PREVIOUS_FRAME
/// Light sample (lightIndex, uv) as the previous frame placed its light (same light list:
/// moving instances neither add nor remove emitters).
LightPoint evalLightPointPrev(uint lightIndex, vec2 uv, vec3 posW) {
    return lightIndex < gSceneConstants.lightCount ? evalLightPointOf(gPrevLights[lightIndex], uv, posW) : invalidLightPoint();
}
#endif

/// BRDF·cos·Le·G without visibility; zero below the geometric surface (as DirectLighting).
vec3 unshadowedContribution(Surface s, LightPoint lp) {
    if (!s.valid || !lp.valid || dot(lp.dir, s.Ng) <= 0.0) return vec3(0.0);
    return max(finiteOrZero(evalBrdfCosine(s.mtl, s.N, s.V, lp.dir) * lp.radianceG), vec3(0.0));
}

// ---- Shadow rays ------------------------------------------------------------------------------

/// The shadow ray from s toward the light point, lifted off both ends (shadowRayToward).
ShadowRay shadowRayOf(Surface s, LightPoint lp) { return shadowRayToward(s.posW, s.Ng, lp.dir, lp.distance, lp.normal); }

/// True if nothing blocks the shadow ray from s to the light point.
bool traceShadowRay(Surface s, LightPoint lp) {
    ShadowRay r = shadowRayOf(s, lp);
    return traceVisibility(r.origin, r.dir, r.tMax);
}

#ifdef SCENE_PREVIOUS_FRAME
/// The same ray in the previous frame's scene (for a shading point of the previous frame).
bool traceShadowRayPrev(Surface s, LightPoint lp) {
    ShadowRay r = shadowRayOf(s, lp);
    return traceVisibilityPrev(r.origin, r.dir, r.tMax);
}
#endif

// ---- The visibility cache, the final visibility rule, the cache in selection ------------------
#include "RenderPasses/ReSTIRDI/VisCacheHooks.glsl"
#include "RenderPasses/ReSTIRDI/Visibility/FinalVisibility.glsl"
#include "RenderPasses/ReSTIRDI/CacheSelection.glsl"

// ---- Stage prologue and epilogue ---------------------------------------------------------------

/// How every per-pixel stage begins: the cache's per-invocation statistics reset, and this
/// invocation's pixel (as unsigned and signed coordinates) and whether it lies in the frame.
void beginPixelStage(out uvec2 pixel, out ivec2 ip, out bool inside) {
    visCacheBeginInvocation();
    pixel = gl_GlobalInvocationID.xy;
    ip = ivec2(pixel);
    inside = all(lessThan(pixel, gFrameDim));
}

/// How every stage ends, from uniform control flow: a record kept for after the subgroup's
/// lookups is made, the non-finite values the stage met are counted and the cache's statistics
/// flushed.
void endStage() {
    flushDeferredRecord();
    countEvents(kCounterNonFinite, gNonFiniteValues);
    visCacheEndInvocation();
}

/// The RIS target p̂(y) at shading point s (Bitterli et al. 2020, §3: p̂ ∝ unshadowed f).
float targetFunction(Surface s, LightPoint lp) {
    float t = finiteOrZero(luminance(unshadowedContribution(s, lp)) * targetVisibilityFactor(s, lp));
    return t > 0.0 ? t : 0.0;
}


// ---- BRDF sampling (the BRDF candidate of the initial RIS) --------------------------------------

float ggxAlpha2(SurfaceMaterial m) {
    float roughness = clamp(m.roughness, 0.02, 1.0); // as evalBrdfCosine()
    return roughness * roughness * roughness * roughness;
}

/// Probability of sampling the GGX lobe rather than the cosine lobe: the lobes' rough albedo
/// ratio (Fresnel at normal incidence vs. diffuse colour), kept in [0.1, 0.9] so both lobes
/// always have a chance.
float specularLobeProbability(SurfaceMaterial m) {
    float specular = luminance(mix(vec3(0.04), m.baseColor, m.metallic));
    float diffuse = luminance(m.baseColor) * (1.0 - m.metallic);
    float total = specular + diffuse;
    return total > 0.0 ? clamp(specular / total, 0.1, 0.9) : 0.5;
}

/// Solid-angle pdf of sampleBrdfDirection(): one-sample MIS mixture of a cosine lobe and GGX
/// normal-distribution sampling, pdf_h = D·cos θ_h, pdf_ω = pdf_h / (4 V·H) (Walter et al. 2007, Eq. 14, 38).
float brdfDirectionPdf(Surface s, vec3 L) {
    float NdotL = dot(s.N, L);
    if (NdotL <= 0.0) return 0.0;
    float pSpecular = specularLobeProbability(s.mtl);
    vec3 H = normalize(s.V + L);
    float NdotH = max(dot(s.N, H), 0.0), VdotH = dot(s.V, H);
    float pdfSpecular = VdotH > 0.0 ? ggxD(NdotH, ggxAlpha2(s.mtl)) * NdotH / (4.0 * VdotH) : 0.0;
    float pdf = (1.0 - pSpecular) * NdotL * M_1_PI + pSpecular * pdfSpecular;
    return pdf > 0.0 && !isinf(pdf) ? pdf : 0.0;
}

vec3 sampleBrdfDirection(Surface s, vec3 u) {
    vec3 T, B;
    branchlessONB(s.N, T, B);
    float phi = 2.0 * M_PI * u.y;
    if (u.z < specularLobeProbability(s.mtl)) {
        // GGX half vector: cos²θ_h = (1 - u) / (1 + (α² - 1) u) (Walter et al. 2007, Eq. 35).
        float a2 = ggxAlpha2(s.mtl);
        float cosTheta = sqrt(max((1.0 - u.x) / (1.0 + (a2 - 1.0) * u.x), 0.0));
        float sinTheta = sqrt(max(1.0 - cosTheta * cosTheta, 0.0));
        vec3 H = normalize(sinTheta * cos(phi) * T + sinTheta * sin(phi) * B + cosTheta * s.N);
        return reflect(-s.V, H);
    }
    float r = sqrt(u.x);
    return normalize(r * cos(phi) * T + r * sin(phi) * B + sqrt(max(1.0 - u.x, 0.0)) * s.N);
}

/// The BRDF technique's pdf of generating light point lp, converted to area measure
/// (pdf_A = pdf_ω·|cos θ_light|/d²); 0 for punctual lights, which a direction cannot hit.
float brdfPointPdf(Surface s, LightPoint lp) {
    if (!lp.isArea || !lp.valid) return 0.0;
    float pdf = brdfDirectionPdf(s, lp.dir) * lp.cosLight / (lp.distance * lp.distance);
    return pdf > 0.0 && !isinf(pdf) ? pdf : 0.0;
}

// ---- MIS bias correction (temporal and spatial reuse) -------------------------------------------

/// p̂ of light point lp at another domain's shading point `d`, as its MIS weights need it
/// (Bitterli et al. 2020, §4.3 / Alg. 6 with MIS weights): Basic and Pairwise trust p̂
/// unshadowed; RayTraced multiplies by the visibility at `d` in that domain's frame (this one,
/// or with `previousFrame` the previous one), one shadow ray, counted in `rays`.
float targetAtDomain(Surface d, LightPoint lp, bool previousFrame, inout uint rays) {
    float t = targetFunction(d, lp);
    if (t > 0.0 && gBiasCorrection == kBiasCorrectionRayTraced) {
        ++rays;
#ifdef SCENE_PREVIOUS_FRAME
        bool visible = previousFrame ? traceShadowRayPrev(d, lp) : traceShadowRay(d, lp);
#else
        bool visible = traceShadowRay(d, lp);
#endif
        if (!visible) t = 0.0;
    }
    return t;
}

/// targetAtDomain of sample (lightIndex, uv) at a shading point `d` of this frame.
float domainTarget(Surface d, uint lightIndex, vec2 uv, inout uint rays) {
    return targetAtDomain(d, evalLightPoint(lightIndex, uv, d.posW), false, rays);
}

// ---- Pairwise MIS (temporal and spatial reuse) -------------------------------------------------
//
// The generalized pairwise MIS of Lin et al. 2022 (Generalized Resampled Importance Sampling),
// as in Wyman et al.'s ReSTIR course notes (2023) and RTXDI's pairwise mode, with confidence
// weights and the canonical input kept defensively:
// the canonical input c (the pixel's own reservoir, confidence M_c) is compared with each other
// input i (M_i) alone, the others' confidence M_o = M_sum − M_c standing in for i's side:
//   m_i(y) = (M_i / M_sum) · M_o p̂_i(y) / (M_o p̂_i(y) + M_c p̂_c(y))
//   m_c(y) = M_c / M_sum + Σ_i (M_i / M_sum) · M_c p̂_c(y) / (M_c p̂_c(y) + M_o p̂_i(y))
// The weights of all inputs sum to 1 at every y, so input k enters with m_k(y_k)·p̂_c(y_k)·W_k
// and W = Σ weights / p̂_c(y), with no further normalization. It costs two target evaluations per
// input and no ray: p̂ is unshadowed, so like Basic it is biased where visibility differs between
// the inputs' surfaces (with candidate visibility a reservoir's W is that of p̂·V).

/// m_i(y_i) of a non-canonical input: p̂_i(y_i) = `targetOwn`, p̂_c(y_i) = `targetCanonical`.
float pairwiseWeightOfInput(float Mc, float Mi, float Msum, float targetOwn, float targetCanonical) {
    float mine = (Msum - Mc) * targetOwn;
    float denominator = mine + Mc * targetCanonical;
    return denominator > 0.0 ? (Mi / Msum) * mine / denominator : 0.0;
}

/// Input i's term of m_c(y_c): p̂_c(y_c) = `targetCanonical`, p̂_i(y_c) = `targetAtInput`.
float pairwiseCanonicalTerm(float Mc, float Mi, float Msum, float targetCanonical, float targetAtInput) {
    float canonical = Mc * targetCanonical;
    float denominator = canonical + (Msum - Mc) * targetAtInput;
    return denominator > 0.0 ? (Mi / Msum) * canonical / denominator : 0.0;
}

#ifdef SCENE_PREVIOUS_FRAME
/// The Jacobian |dA_now / dA_prev| of temporal reuse's shift, which keeps (light, uv): uv is a
/// point's barycentric parameterization (sampleLight), so on a triangle the map from last
/// frame's triangle to this frame's is affine and its Jacobian is the ratio of the two areas,
/// whatever transform changed them (a scale, non-uniform or negative, of the node or a parent).
/// Rigid motion keeps the area: exactly 1 then, and for punctual lights (counting measure).
/// 0 where last frame's triangle had no area (it could not have been sampled).
float shiftJacobian(uint lightIndex) {
    if (lightIndex >= gSceneConstants.lightCount) return 0.0;
    LightData now = gLights[lightIndex], prev = gPrevLights[lightIndex];
    if (lightType(now) != kLightTriangle) return 1.0;
    // An unmoved triangle: exactly 1, also where its area overflows a float (inf / inf).
    if (all(equal(now.p0, prev.p0)) && all(equal(now.p1, prev.p1)) && all(equal(now.p2, prev.p2))) return 1.0;
    float areaNow = length(cross(now.p1.xyz - now.p0.xyz, now.p2.xyz - now.p0.xyz));
    float areaPrev = length(cross(prev.p1.xyz - prev.p0.xyz, prev.p2.xyz - prev.p0.xyz));
    return areaPrev > 0.0 ? areaNow / areaPrev : 0.0;
}

/// p̂ of the sample at a shading point `d` of the PREVIOUS frame, as that frame's target was:
/// its light where the previous frame placed it and, for RayTraced, visibility in the previous
/// frame's scene. With this frame's occluders or lights instead, a temporal MIS weight is that
/// of another target than the one the history was resampled with, and the estimate is biased
/// wherever something moved (Bitterli et al. 2020, §4.3: p̂_k is domain k's own target).
/// Returned in THIS frame's area measure, p̂_prev(y)·|dA_prev / dA_now| (Lin et al. 2022, GRIS:
/// a shifted domain's target enters the MIS weights times the inverse shift's Jacobian), so it
/// compares with this frame's p̂ where the sample's triangle changed its area. That makes the
/// weights the balance heuristic of the two domains' densities. Weights that sum to one keep the
/// mean either way: what corrects the mean is the history's W·shiftJacobian.
float previousDomainTarget(Surface d, uint lightIndex, vec2 uv, inout uint rays) {
    float t = targetAtDomain(d, evalLightPointPrev(lightIndex, uv, d.posW), true, rays);
    float jacobian = shiftJacobian(lightIndex);
    return jacobian > 0.0 ? t / jacobian : 0.0;
}
#endif

#endif
