#include "Mogwai/FalcorSceneBindings.h"
#include "Core/Log.h"
#include "Core/Math.h"
#include "Mogwai/Mogwai.h"
#include "Scene/Scene.h"
#include <pybind11/operators.h>
#include <cmath>
#include <utility>

namespace py = pybind11;
using namespace pybind11::literals;

namespace viscache {
namespace {

template <int N> using FloatN = glm::vec<N, float, glm::defaultp>;

std::string typeName(py::handle value) { return py::str(value.get_type().attr("__name__")).cast<std::string>(); }

bool isRealNumber(py::handle value) {
    return (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) && !py::isinstance<py::bool_>(value);
}

/// A Python number as a finite float; `where` names the property or argument in the error.
float finiteFloat(py::handle value, const std::string& where) {
    if (!isRealNumber(value)) throw py::type_error(concat(where, ": expected a number, got '", typeName(value), "'"));
    const float f = value.cast<float>();
    if (!std::isfinite(f)) throw py::value_error(concat(where, ": expected a finite number, got ", py::repr(value).cast<std::string>()));
    return f;
}

/// A floatN, or any sequence of N numbers (Falcor scripts also write tuples and lists).
template <int N> FloatN<N> toFloatN(py::handle value, const std::string& where) {
    if (py::isinstance<FloatN<N>>(value)) return value.cast<FloatN<N>>();
    if (py::isinstance<py::sequence>(value) && !py::isinstance<py::str>(value) && py::len(value) == size_t(N)) {
        py::sequence items = py::reinterpret_borrow<py::sequence>(value);
        FloatN<N> result;
        for (int i = 0; i < N; ++i) result[i] = finiteFloat(items[size_t(i)], concat(where, "[", i, "]"));
        return result;
    }
    throw py::type_error(concat(where, ": expected a float", N, " or ", N, " numbers, got ", py::repr(value).cast<std::string>()));
}

/// float3(), float3(s), float3(x, y, z), float3((x, y, z)): Falcor's constructors.
template <int N> FloatN<N> makeFloatN(const py::args& args) {
    const std::string where = concat("float", N, "()");
    if (args.size() == 0) return FloatN<N>(0.0f);
    if (args.size() == 1 && isRealNumber(args[0])) return FloatN<N>(finiteFloat(args[0], where));
    if (args.size() == 1) return toFloatN<N>(args[0], where);
    if (args.size() == size_t(N)) return toFloatN<N>(py::tuple(args), where);
    throw py::type_error(concat(where, ": expected no argument, one number, ", N, " numbers or a sequence of ", N,
                                ", got ", args.size(), " arguments"));
}

template <int N> std::string reprFloatN(const FloatN<N>& v) {
    std::string text = concat("float", N, "(");
    for (int i = 0; i < N; ++i) text += concat(i ? ", " : "", py::repr(py::float_(v[i])).cast<std::string>());
    return text + ")";
}

template <int N> void bindFloatN(py::module_& module) {
    using V = FloatN<N>;
    py::class_<V> cls(module, concat("float", N).c_str(), concat("Falcor's float", N, ": components x, y, ...").c_str());
    cls.def(py::init(&makeFloatN<N>));
    for (int i = 0; i < N; ++i)
        cls.def_property(std::string(1, "xyzw"[i]).c_str(), [i](const V& v) { return v[i]; },
                         [i](V& v, float f) { v[i] = f; });
    cls.def("__len__", [](const V&) { return N; });
    cls.def("__getitem__", [](const V& v, int i) {
        if (i < -N || i >= N) throw py::index_error(concat("float", N, " index ", i, " is outside 0..", N - 1));
        return v[i < 0 ? i + N : i];
    });
    cls.def("__iter__", [](const V& v) {
        py::list items;
        for (int i = 0; i < N; ++i) items.append(v[i]);
        return py::iter(items);
    });
    cls.def("__eq__", [](const V& v, const py::object& other) {
        return py::isinstance<V>(other) && other.cast<V>() == v;
    });
    cls.def("__repr__", &reprFloatN<N>);
    cls.def(py::self + py::self).def(py::self - py::self).def(py::self * py::self).def(py::self * float())
        .def(float() * py::self).def(py::self / float()).def(-py::self);
}

// Falcor's SceneBuilder::Flags, names and bits. None of them changes what is built here: the
// importer always merges nothing, keeps 32-bit indices, and builds one BLAS per mesh.
const std::pair<const char*, uint32_t> kSceneBuilderFlags[] = {
    {"Default", 0x0}, {"None", 0x0}, {"DontMergeMaterials", 0x1}, {"UseOriginalTangentSpace", 0x2},
    {"AssumeLinearSpaceTextures", 0x4}, {"DontMergeMeshes", 0x8}, {"UseSpecGlossMaterials", 0x10},
    {"UseMetalRoughMaterials", 0x20}, {"NonIndexedVertices", 0x40}, {"Force32BitIndices", 0x80},
    {"RTDontMergeStatic", 0x100}, {"RTDontMergeDynamic", 0x200}, {"RTDontMergeInstanced", 0x400},
    {"FlattenStaticMeshInstances", 0x800}, {"DontOptimizeGraph", 0x1000}, {"DontOptimizeMaterials", 0x2000},
    {"DontUseDisplacement", 0x4000}, {"UseCompressedHitInfo", 0x8000}, {"TessellateCurvesIntoPolyTubes", 0x10000},
    {"UseCache", 0x10000000}, {"RebuildCache", 0x20000000},
};

/// The Python IntFlag class of `pairs`, so that values combine with | as Falcor's do.
template <size_t Count>
py::object intFlagClass(const char* name, const std::pair<const char*, uint32_t> (&pairs)[Count]) {
    py::list members;
    for (const auto& [member, value] : pairs) members.append(py::make_tuple(member, value));
    return py::module_::import("enum").attr("IntFlag")(name, members, "module"_a = "falcor");
}

const std::pair<const char*, uint32_t> kTextureChannelFlags[] = {
    {"None", 0x0}, {"Red", 0x1}, {"Green", 0x2}, {"Blue", 0x4}, {"Alpha", 0x8}, {"RGB", 0x7}, {"RGBA", 0xf},
};

/// m.scene: a view, so that a scene replaced by loadScene or unloadScene is noticed.
struct SceneView {
    std::shared_ptr<Mogwai> owner;
    std::shared_ptr<Scene> scene;
};
/// m.scene.camera: the scene's active camera, seen the same way.
struct CameraView : SceneView {};

/// The view's scene, if it is still the loaded one.
Scene& liveScene(const SceneView& view) {
    if (view.owner->scene() != view.scene)
        throwError("m.scene: the scene this object belongs to was unloaded or replaced; read m.scene again");
    return *view.scene;
}

float aspectRatio(const Mogwai& mogwai) { return float(mogwai.frameDims().x) / float(mogwai.frameDims().y); }

/// Falcor's lens: the vertical field of view is 2 atan(frameHeight / (2 focalLength)).
float focalLengthOf(const Camera& camera, const CameraLens& lens) {
    return lens.frameHeight / (2.0f * std::tan(0.5f * camera.verticalFovRadians));
}
void setFieldOfView(Camera& camera, float frameHeight, float focalLength) {
    camera.verticalFovRadians = 2.0f * std::atan(frameHeight / (2.0f * focalLength));
}

float positive(py::handle value, const std::string& where) {
    const float f = finiteFloat(value, where);
    if (f <= 0.0f) throw py::value_error(concat(where, ": expected a number > 0, got ", f));
    return f;
}

void bindCameraPose(py::class_<CameraView>& camera) {
    using Member = vec3 Camera::*;
    const std::pair<const char*, Member> pose[] = {
        {"position", &Camera::position}, {"target", &Camera::target}, {"up", &Camera::up}};
    for (const auto& [name, member] : pose) {
        const std::string where = concat("camera.", name);
        camera.def_property(name, [member = member](const CameraView& v) { return liveScene(v).camera().*member; },
                            [member = member, where](const CameraView& v, const py::object& value) {
                                Scene& scene = liveScene(v);
                                scene.camera().*member = toFloatN<3>(value, where);
                                scene.updateCamera();
                            });
    }
    camera.def_property("name", [](const CameraView& v) { return liveScene(v).camera().name; },
                        [](const CameraView& v, const std::string& name) { liveScene(v).camera().name = name; });
}

void bindCameraLens(py::class_<CameraView>& camera) {
    camera.def_property("focalLength", [](const CameraView& v) {
        return focalLengthOf(liveScene(v).camera(), v.owner->cameraLens());
    }, [](const CameraView& v, const py::object& value) {
        Scene& scene = liveScene(v);
        setFieldOfView(scene.camera(), v.owner->cameraLens().frameHeight, positive(value, "camera.focalLength"));
        scene.updateCamera();
    }, "Focal length in mm; with frameHeight it sets the vertical field of view, as in Falcor.");
    // Falcor keeps the focal length when the film changes: the field of view follows.
    const auto setFrameHeight = [](const CameraView& v, float height) {
        Scene& scene = liveScene(v);
        CameraLens& lens = v.owner->cameraLens();
        const float focalLength = focalLengthOf(scene.camera(), lens);
        lens.frameHeight = height;
        setFieldOfView(scene.camera(), height, focalLength);
        scene.updateCamera();
    };
    camera.def_property("frameHeight", [](const CameraView& v) { liveScene(v); return v.owner->cameraLens().frameHeight; },
                        [setFrameHeight](const CameraView& v, const py::object& value) {
                            setFrameHeight(v, positive(value, "camera.frameHeight"));
                        }, "Film height in mm (Falcor's default 24).");
    camera.def_property("frameWidth", [](const CameraView& v) {
        liveScene(v);
        return v.owner->cameraLens().frameHeight * aspectRatio(*v.owner);
    }, [setFrameHeight](const CameraView& v, const py::object& value) {
        setFrameHeight(v, positive(value, "camera.frameWidth") / aspectRatio(*v.owner));
    }, "Film width in mm: frameHeight times the frame's aspect ratio.");
    camera.def_property("aspectRatio", [](const CameraView& v) { liveScene(v); return aspectRatio(*v.owner); },
                        [](const CameraView& v, const py::object&) {
                            throwError("camera.aspectRatio: it follows the frame size here (", v.owner->frameDims().x, "/",
                                       v.owner->frameDims().y, "); call m.resizeFrameBuffer(width, height) to change it");
                        });
}

void bindCameraDepthRange(py::class_<CameraView>& camera) {
    camera.def_property("nearPlane", [](const CameraView& v) { return liveScene(v).camera().nearZ; },
                        [](const CameraView& v, const py::object& value) {
                            Scene& scene = liveScene(v);
                            const float nearZ = positive(value, "camera.nearPlane");
                            if (nearZ >= scene.camera().farZ)
                                throw py::value_error(concat("camera.nearPlane: expected less than farPlane (", scene.camera().farZ, "), got ", nearZ));
                            scene.camera().nearZ = nearZ;
                            scene.updateCamera();
                        });
    camera.def_property("farPlane", [](const CameraView& v) { return liveScene(v).camera().farZ; },
                        [](const CameraView& v, const py::object& value) {
                            Scene& scene = liveScene(v);
                            const float farZ = positive(value, "camera.farPlane");
                            if (farZ <= scene.camera().nearZ)
                                throw py::value_error(concat("camera.farPlane: expected more than nearPlane (", scene.camera().nearZ, "), got ", farZ));
                            scene.camera().farZ = farZ;
                            scene.updateCamera();
                        });
}

/// Falcor's lens values kept per scene: the thin lens (focalDistance, apertureRadius), which the
/// camera rays follow, and exposure values, which are only kept and read back.
void bindLensValues(py::class_<CameraView>& camera) {
    struct LensValue {
        const char* name;
        float CameraLens::*member;
        bool zeroAllowed;
        bool rendered; ///< part of the thin lens, handed to the scene
        const char* doc;
    };
    const LensValue values[] = {
        {"focalDistance", &CameraLens::focalDistance, false, true, "View depth that stays in focus, scene units."},
        {"apertureRadius", &CameraLens::apertureRadius, true, true, "Lens radius, scene units; 0 is a pinhole."},
        {"shutterSpeed", &CameraLens::shutterSpeed, false, false, "Kept and read back; exposure is the ToneMapper's."},
        {"ISOSpeed", &CameraLens::isoSpeed, false, false, "Kept and read back; exposure is the ToneMapper's."},
    };
    for (const LensValue& lensValue : values) {
        const std::string where = concat("camera.", lensValue.name);
        camera.def_property(lensValue.name, [member = lensValue.member](const CameraView& v) {
            liveScene(v);
            return v.owner->cameraLens().*member;
        }, [lensValue, where](const CameraView& v, const py::object& value) {
            Scene& scene = liveScene(v);
            const float f = lensValue.zeroAllowed ? finiteFloat(value, where) : positive(value, where);
            if (f < 0.0f) throw py::value_error(concat(where, ": expected a number >= 0, got ", f));
            CameraLens& lens = v.owner->cameraLens();
            lens.*(lensValue.member) = f;
            if (lensValue.rendered) scene.setLens(lens.focalDistance, lens.apertureRadius);
        }, lensValue.doc);
    }
}

} // namespace

py::object sceneView(const std::shared_ptr<Mogwai>& mogwai) {
    if (!mogwai->scene()) return py::none();
    return py::cast(SceneView{mogwai, mogwai->scene()});
}

void loadSceneWithFlags(Mogwai& mogwai, const std::string& path, const py::object& buildFlags) {
    if (!py::isinstance<py::int_>(buildFlags) || py::isinstance<py::bool_>(buildFlags))
        throw py::type_error(concat("loadScene('", path, "'): buildFlags: expected SceneBuilderFlags, got '", typeName(buildFlags), "'"));
    const long long bits = buildFlags.cast<long long>();
    long long known = 0;
    for (const auto& [name, value] : kSceneBuilderFlags) known |= value;
    if (bits < 0 || (bits & ~known) != 0)
        throw py::value_error(concat("loadScene('", path, "'): buildFlags ", bits, " has bits that are no SceneBuilderFlags"));
    for (const auto& [name, value] : kSceneBuilderFlags)
        if (value != 0 && (bits & value) == value)
            logInfo("loadScene('", path, "'): SceneBuilderFlags.", name, " changes nothing here (docs/USAGE.md)");
    mogwai.loadScene(path);
}

void bindFalcorScene(py::module_& module) {
    bindFloatN<2>(module);
    bindFloatN<3>(module);
    bindFloatN<4>(module);
    module.attr("SceneBuilderFlags") = intFlagClass("SceneBuilderFlags", kSceneBuilderFlags);
    module.attr("TextureChannelFlags") = intFlagClass("TextureChannelFlags", kTextureChannelFlags);

    py::class_<CameraView> camera(module, "Camera", "The loaded scene's active camera (Falcor's m.scene.camera).");
    bindCameraPose(camera);
    bindCameraLens(camera);
    bindCameraDepthRange(camera);
    bindLensValues(camera);
    py::class_<SceneView>(module, "Scene", "The loaded scene (Falcor's m.scene); None without one.")
        .def_property_readonly("camera", [](const SceneView& v) {
            liveScene(v);
            return CameraView{{v.owner, v.scene}};
        })
        .def_property_readonly("path", [](const SceneView& v) { return liveScene(v).path(); });
}

} // namespace viscache
