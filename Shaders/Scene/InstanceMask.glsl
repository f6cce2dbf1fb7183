// The TLAS instance masks, defined once for Source/Scene/Scene.cpp (which writes them) and the
// shaders (which trace with them): this header compiles as GLSL and as C++.
#ifndef VISCACHE_SCENE_INSTANCE_MASK_GLSL
#define VISCACHE_SCENE_INSTANCE_MASK_GLSL
#include "VisCache/Portable.glsl"

VC_BEGIN_NAMESPACE

/// Every instance has this bit; scene rays trace with every bit (0xff) and see them all.
const uint kInstanceMaskGeometry = 0x01u;
/// Instances that hold emissive triangles have this one too: a ray traced with it alone sees
/// the emitters and nothing that could occlude them (ReSTIR DI's BRDF candidates without the
/// candidate test).
const uint kInstanceMaskEmitter = 0x02u;

VC_END_NAMESPACE

#endif
