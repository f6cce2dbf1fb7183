#ifndef VISCACHE_COMMON_MATH_GLSL
#define VISCACHE_COMMON_MATH_GLSL

const float M_PI = 3.14159265358979323846;
const float M_1_PI = 0.318309886183790671538;
const float FLT_MAX = 3.402823466e+38;

float luminance(vec3 rgb) { return dot(rgb, vec3(0.2126, 0.7152, 0.0722)); }

bool isFiniteVec(vec3 v) { return !(any(isnan(v)) || any(isinf(v))); }

/// An orthonormal basis around n (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
void branchlessONB(vec3 n, out vec3 b1, out vec3 b2) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float b = n.x * n.y * a;
    b1 = vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    b2 = vec3(b, s + n.y * n.y * a, -n.y);
}

/// Offsets a ray origin along the geometric normal so the ray does not re-hit its own surface
/// (Wächter & Binder 2019, "A Fast and Robust Method for Avoiding Self-Intersection"): 256 ulps
/// of each coordinate (float precision falls with distance from 0), and near the origin, where
/// ulps vanish but the intersection error of the triangles around does not, a fixed offset.
/// Wächter & Binder fix that offset (2^-16) and the region it applies in (within 2^-5 of 0) as
/// absolute lengths for scenes of unit size; here both are fractions of `magnitude`, the largest
/// absolute coordinate of the scene's geometry (which bounds every triangle's intersection
/// error), so a scene scaled by s offsets by s times as much and renders the same image. With
/// magnitude 1 this is Wächter & Binder's function exactly.
vec3 offsetRayOrigin(vec3 p, vec3 n, float magnitude) {
    const float kOrigin = 1.0 / 32.0, kFloatScale = 1.0 / 65536.0, kIntScale = 256.0;
    ivec3 of = ivec3(kIntScale * n);
    vec3 pi = vec3(intBitsToFloat(floatBitsToInt(p.x) + (p.x < 0.0 ? -of.x : of.x)),
                   intBitsToFloat(floatBitsToInt(p.y) + (p.y < 0.0 ? -of.y : of.y)),
                   intBitsToFloat(floatBitsToInt(p.z) + (p.z < 0.0 ? -of.z : of.z)));
    float origin = kOrigin * magnitude, offset = kFloatScale * magnitude;
    return vec3(abs(p.x) < origin ? p.x + offset * n.x : pi.x,
                abs(p.y) < origin ? p.y + offset * n.y : pi.y,
                abs(p.z) < origin ? p.z + offset * n.z : pi.z);
}

#endif
