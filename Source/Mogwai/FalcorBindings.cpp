#include "Mogwai/FalcorBindings.h"
#include "Core/Device.h"
#include "Core/ImageIO.h"
#include "Core/Log.h"
#include "Mogwai/FalcorSceneBindings.h"
#include "Mogwai/Mogwai.h"
#include "Mogwai/MogwaiOptions.h"
#include "Mogwai/PythonJson.h"
#include "RenderGraph/PluginRegistry.h"
#include "RenderGraph/RenderGraph.h"
#include "Scene/Scene.h"
#include <pybind11/eval.h>
#include <pybind11/stl.h>
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace py = pybind11;
using namespace pybind11::literals;

namespace viscache {
namespace {

const char* const kDeviceAttribute = "_device";

/// m.frameCapture: its capture() needs the runner's active graph and last frame, so the Python
/// object is a view onto the runner rather than the FrameCapture itself.
struct FrameCaptureView {
    std::shared_ptr<Mogwai> owner;
};

/// Registers `f` under Falcor's camelCase name and the snake_case name of newer Falcor scripts.
template <typename Class, typename Func, typename... Extra>
void defAliased(Class& cls, const char* snakeName, const char* camelName, Func&& f, const Extra&... extra) {
    cls.def(snakeName, f, extra...);
    cls.def(camelName, std::forward<Func>(f), extra...);
}

Properties toProperties(const py::object& dict, const std::string& owner) {
    if (dict.is_none()) return Properties();
    if (!py::isinstance<py::dict>(dict))
        throw py::type_error(concat(owner, ": expected a dict of properties, got '",
                                    py::str(dict.get_type().attr("__name__")).cast<std::string>(), "'"));
    return Properties(pythonToJson(dict, owner));
}

/// Only True or False: pybind11 would also take None or any object with __bool__ for a bool.
bool boolArgument(const py::object& value, const char* where) {
    if (!py::isinstance<py::bool_>(value))
        throw py::type_error(concat(where, ": expected True or False, got '",
                                    py::str(value.get_type().attr("__name__")).cast<std::string>(), "'"));
    return value.cast<bool>();
}

std::string graphName(const py::object& graph, const char* where) {
    if (py::isinstance<RenderGraph>(graph)) return graph.cast<RenderGraph&>().getName();
    if (py::isinstance<py::str>(graph)) return graph.cast<std::string>();
    throw py::type_error(concat(where, ": expected a RenderGraph or a graph name, got '",
                                py::str(graph.get_type().attr("__name__")).cast<std::string>(), "'"));
}

std::vector<uint64_t> frameList(const py::iterable& frames, const char* where) {
    std::vector<uint64_t> list;
    for (py::handle item : frames) {
        if (!py::isinstance<py::int_>(item) || py::isinstance<py::bool_>(item))
            throw py::type_error(concat(where, ": frame numbers must be integers, got ", py::repr(item).cast<std::string>()));
        int64_t frame = item.cast<int64_t>();
        if (frame < 0) throw py::value_error(concat(where, ": frame numbers must be >= 0, got ", frame));
        list.push_back(uint64_t(frame));
    }
    return list;
}

/// markOutput's mask: a TextureChannelFlags (any int; the graph checks the value), None for RGB.
TextureChannelFlags channelMask(const py::object& mask, const std::string& output) {
    if (mask.is_none()) return TextureChannelFlags::RGB;
    if (!py::isinstance<py::int_>(mask) || py::isinstance<py::bool_>(mask))
        throw py::type_error(concat("markOutput('", output, "'): mask: expected TextureChannelFlags, got '",
                                    py::str(mask.get_type().attr("__name__")).cast<std::string>(), "'"));
    const long long value = mask.cast<long long>();
    if (value < 0 || value > 0xff)
        throw py::value_error(concat("markOutput('", output, "'): mask ", value, " is no TextureChannelFlags value"));
    return static_cast<TextureChannelFlags>(value);
}

py::dict statisticsToPython(const Mogwai& mogwai) {
    const FrameStatistics& frame = mogwai.lastFrame();
    uvec2 dims = mogwai.frameDims();
    py::dict timings;
    for (const auto& [region, ms] : frame.timings) timings[py::str(region)] = ms;

    // One entry per executed pass: its GPU time and whatever counters it reported.
    py::dict passes;
    std::shared_ptr<RenderGraph> graph = mogwai.activeGraph();
    std::vector<std::string> passNames = graph ? graph->getExecutionOrder() : std::vector<std::string>{};
    for (const auto& [pass, counters] : frame.passStatistics)
        if (std::find(passNames.begin(), passNames.end(), pass) == passNames.end()) passNames.push_back(pass);
    for (const std::string& pass : passNames) {
        py::dict entry;
        for (const auto& [region, ms] : frame.timings)
            if (region == pass) entry["ms"] = ms;
        auto counters = frame.passStatistics.find(pass);
        if (counters != frame.passStatistics.end())
            for (const auto& [key, value] : counters->second) entry[py::str(key)] = value;
        passes[py::str(pass)] = entry;
    }

    py::dict stats;
    stats["graph"] = graph ? py::cast(graph->getName()) : py::none();
    stats["frame"] = frame.frame;
    stats["frameMs"] = frame.frameMs;
    stats["meanFrameMs"] = mogwai.meanFrameMs();
    stats["framesRendered"] = mogwai.framesRendered();
    stats["shadowRays"] = frame.shadowRays;
    stats["shadowRaysPerPixel"] = frame.shadowRays / (double(dims.x) * double(dims.y));
    stats["timings"] = timings;
    stats["passes"] = passes;
    return stats;
}

std::shared_ptr<Mogwai> createMogwai(uint32_t width, uint32_t height, bool validation) {
    py::module_ falcor = py::module_::import("falcor");
    std::shared_ptr<Device> device;
    py::object current = py::getattr(falcor, kDeviceAttribute, py::none());
    if (!current.is_none()) {
        device = current.cast<std::shared_ptr<Device>>();
        // Graphs already created live on the current device, so it is reused; it cannot gain
        // validation after the fact.
        if (validation && !device->validationEnabled())
            throwError("falcor.Mogwai(validation=True): the current device was created without validation; "
                       "create the Mogwai before the first RenderGraph, or set VISCACHE_VALIDATION=1");
    } else {
        DeviceDesc desc;
        desc.enableValidation = validation;
        device = Device::create(desc);
        setCurrentDevice(device);
    }
    return Mogwai::create(device, uvec2(width, height));
}

void bindDevice(py::module_& module) {
    py::class_<Device, std::shared_ptr<Device>>(module, "Device", "The Vulkan device graphs are created on.")
        .def_property_readonly("name", &Device::name)
        .def_property_readonly("validation_enabled", &Device::validationEnabled)
        .def_property_readonly("validation_message_count", &Device::validationMessageCount)
        .def_property_readonly("validation_messages", &Device::validationMessages)
        .def("__repr__", [](const Device& d) { return concat("<falcor.Device '", d.name(), "'>"); });
    module.def("device", &currentDevice, "The device RenderGraph(name) creates graphs on (created on first use).");
}

// Falcor's enums for pass options, as scripts name them (ToneMapOp.Aces): Python enum.Enum
// classes made with the functional API, since a value only ever travels as its name, the
// string the pass reads (pythonToJson converts it), so a script may write either. (pybind11's
// py::enum_ would do as well, but its types outlive the interpreter: LeakSanitizer reports
// their function records at exit.)
void bindOptionEnums(py::module_& module) {
    const py::object enumType = py::module_::import("enum").attr("Enum");
    const std::pair<const char*, const char*> enums[] = {
        {"ToneMapOp", "Linear Reinhard ReinhardModified HejiHableAlu HableUc2 Aces"},
        {"ExposureMode", "AperturePriority ShutterPriority"},
        {"AccumulatePrecision", "Double Single SingleCompensated"},
        {"AccumulateOverflowMode", "Stop Reset EMA"},
        {"SamplePattern", "Center DirectX Halton Stratified Uniform"},
        {"TexLODMode", "Mip0 RayCones RayDiffs"},
        {"CullMode", "CullNone CullFront CullBack"},
        {"IOSize", "Default Fixed Full Half Quarter Double"},
        {"RTXDIMode", "NoResampling SpatialResampling TemporalResampling SpatiotemporalResampling"},
        {"RTXDIBiasCorrection", "Off Basic Pairwise RayTraced"},
    };
    for (const auto& [name, values] : enums) module.attr(name) = enumType(name, values, "module"_a = "falcor");
}

void bindRenderGraph(py::module_& module) {
    bindOptionEnums(module);
    py::class_<RenderPass, std::shared_ptr<RenderPass>>(module, "RenderPass", "A pass of a render graph.")
        .def_property_readonly("name", &RenderPass::getName)
        .def_property_readonly("type", &RenderPass::getType)
        .def_property(
            "properties", [](const RenderPass& pass) { return jsonToPython(pass.getProperties().toJson()); },
            [](RenderPass& pass, const py::object& dict) {
                const Properties props = toProperties(dict, concat("pass '", pass.getName(), "' properties"));
                try {
                    pass.setProperties(props);
                } catch (const Exception& e) {
                    throwError("pass '", pass.getName(), "' of type '", pass.getType(), "': cannot set its properties: ", e.what());
                }
            },
            "The pass's properties; setting them remakes the pass from the new ones in place (as updatePass does).")
        .def_property_readonly("statistics", &RenderPass::getStatistics)
        .def("getDictionary", [](const RenderPass& pass) { return jsonToPython(pass.getProperties().toJson()); },
             "The pass's properties, as Falcor's RenderPass.getDictionary() gives them.")
        .def("__repr__", [](const RenderPass& pass) {
            return concat("<falcor.RenderPass '", pass.getName(), "' of type '", pass.getType(), "'>");
        });
    // Falcor 5-7 scripts: pass = createPass(type, dict), then graph.addPass(pass, name).
    // Falcor 5-6 scripts build RTXDIPass's options as RTXDIOptions(mode=..., ...); Falcor 7+
    // scripts as a dict. Both are the same dict here.
    module.def("RTXDIOptions", [](const py::kwargs& options) { return py::dict(options); },
               "Falcor's RTXDI options as keyword arguments: the dict RTXDIPass's 'options' takes.");
    module.def("createPass", [](const std::string& type, const py::object& dict) {
        try {
            return PluginRegistry::instance().createPass(type, currentDevice(), toProperties(dict, concat("createPass('", type, "') properties")));
        } catch (const Exception& e) {
            throwError("createPass('", type, "'): ", e.what());
        }
    }, "type"_a, "properties"_a = py::none(),
               "Creates a pass of `type` that belongs to no graph yet (Falcor's createPass); add it with graph.addPass(pass, name).");

    py::class_<RenderGraph, std::shared_ptr<RenderGraph>> graph(module, "RenderGraph",
                                                                 "A graph of render passes (Falcor's RenderGraph).");
    graph.def(py::init([](const std::string& name) { return RenderGraph::create(currentDevice(), name); }),
              "name"_a = "RenderGraph");
    graph.def_property_readonly("name", &RenderGraph::getName);
    defAliased(graph, "create_pass", "createPass",
               [](RenderGraph& g, const std::string& name, const std::string& type, const py::object& dict) {
                   return g.createPass(name, type, toProperties(dict, concat("pass '", name, "' properties")));
               },
               "name"_a, "type"_a, "properties"_a = py::none());
    defAliased(graph, "add_pass", "addPass", &RenderGraph::addPass, "pass_"_a, "name"_a);
    defAliased(graph, "remove_pass", "removePass", &RenderGraph::removePass, "name"_a);
    defAliased(graph, "update_pass", "updatePass",
               [](RenderGraph& g, const std::string& name, const py::object& dict) {
                   g.updatePass(name, toProperties(dict, concat("pass '", name, "' properties")));
               },
               "name"_a, "properties"_a);
    defAliased(graph, "get_pass", "getPass", [](const RenderGraph& g, const std::string& name) {
        // A missing pass is a KeyError, as for a dict lookup (the graph itself throws its own error).
        std::vector<std::string> names = g.getPassNames();
        if (std::find(names.begin(), names.end(), name) == names.end())
            throw py::key_error(concat("graph '", g.getName(), "' has no pass named '", name, "'"));
        return g.getPass(name);
    }, "name"_a);
    defAliased(graph, "add_edge", "addEdge", &RenderGraph::addEdge, "src"_a, "dst"_a);
    defAliased(graph, "remove_edge", "removeEdge", &RenderGraph::removeEdge, "src"_a, "dst"_a);
    defAliased(graph, "mark_output", "markOutput", [](RenderGraph& g, const std::string& name, const py::object& mask) {
        g.markOutput(name, channelMask(mask, name));
    }, "name"_a, "mask"_a = py::none(), "Marks an output; `mask` (TextureChannelFlags, default RGB) picks what a capture writes.");
    defAliased(graph, "unmark_output", "unmarkOutput", &RenderGraph::unmarkOutput, "name"_a);
    graph.def_property_readonly("passes", &RenderGraph::getPassNames);
    graph.def_property_readonly("outputs", &RenderGraph::getOutputs);
    graph.def_property_readonly("execution_order", &RenderGraph::getExecutionOrder,
                                "Passes in the order of the last compile (culled passes omitted).");
    graph.def_property_readonly("statistics", &RenderGraph::getStatistics);
    graph.def("__repr__", [](const RenderGraph& g) { return concat("<falcor.RenderGraph '", g.getName(), "'>"); });
}

void bindClock(py::module_& module) {
    py::class_<Clock>(module, "Clock", "Scene time derived from the frame number: time = frame / framerate.")
        .def_property("frame", &Clock::frame, [](Clock& c, int64_t frame) {
            if (frame < 0) throw py::value_error(concat("clock.frame must be >= 0, got ", frame));
            c.setFrame(uint64_t(frame));
        })
        .def_property("time", &Clock::time, &Clock::setTime)
        .def_property("framerate", &Clock::framerate, &Clock::setFramerate)
        .def_property_readonly("paused", &Clock::isPaused)
        .def("pause", &Clock::pause)
        .def("play", &Clock::play);
}

void bindFrameCapture(py::module_& module) {
    py::class_<FrameCaptureView> capture(module, "FrameCapture",
                                         "Writes marked outputs to <outputDir>/<baseFilename>.<Pass.field>.<frame><mask suffix>.exr.");
    for (const char* name : {"outputDir", "output_dir"})
        capture.def_property(name, [](const FrameCaptureView& v) { return v.owner->frameCapture().outputDir(); },
                             [](FrameCaptureView& v, const std::string& dir) { v.owner->frameCapture().setOutputDir(dir); });
    for (const char* name : {"baseFilename", "base_filename"})
        capture.def_property(name, [](const FrameCaptureView& v) { return v.owner->frameCapture().baseFilename(); },
                             [](FrameCaptureView& v, const std::string& base) { v.owner->frameCapture().setBaseFilename(base); });
    // `frames` is Falcor 4's name of addFrames.
    for (const char* name : {"add_frames", "addFrames", "frames"}) {
        const std::string where = concat("frameCapture.", name);
        capture.def(name, [where](FrameCaptureView& v, const py::object& graph, const py::iterable& frames) {
            v.owner->frameCapture().addFrames(graphName(graph, where.c_str()), frameList(frames, where.c_str()));
        }, "graph"_a, "frames"_a);
    }
    capture.def("pending_frames", [](const FrameCaptureView& v, const py::object& graph) {
        return v.owner->frameCapture().pendingFrames(graphName(graph, "frameCapture.pending_frames"));
    }, "graph"_a);
    capture.def("capture", [](FrameCaptureView& v) { return v.owner->capture(); },
                "Captures the active graph's marked outputs of the last rendered frame now; returns the paths.");
    capture.def_property("captureAllOutputs", [](const FrameCaptureView& v) { return v.owner->frameCapture().captureAllOutputs(); },
                         [](FrameCaptureView& v, const py::object& all) {
                             v.owner->frameCapture().setCaptureAllOutputs(boolArgument(all, "frameCapture.captureAllOutputs"));
                         }, "Also capture every unmarked output of the executed passes (as RGB).");
}

void bindRunner(py::module_& module) {
    bindClock(module);
    bindFrameCapture(module);

    py::class_<Mogwai, std::shared_ptr<Mogwai>> mogwai(module, "Mogwai",
        "The headless runner; in a mogwai script it is the predefined `m`.");
    mogwai.def(py::init(&createMogwai), "width"_a = 256, "height"_a = 256, "validation"_a = false);
    defAliased(mogwai, "load_scene", "loadScene", &loadSceneWithFlags, "path"_a,
               "buildFlags"_a = py::int_(0), "Loads a glTF scene; buildFlags (SceneBuilderFlags) change nothing here.");
    defAliased(mogwai, "unload_scene", "unloadScene", &Mogwai::unloadScene);
    mogwai.def_property_readonly("scene", &sceneView, "The loaded scene (its `camera`), None without one.");
    mogwai.def("script", [](Mogwai&, const std::string& path) { runScriptFile(path); }, "path"_a,
               "Runs a Python script file in the script namespace (Falcor's m.script).");
    mogwai.def_property("ui", &Mogwai::uiEnabled, [](Mogwai& m, const py::object& show) {
        m.setUiEnabled(boolArgument(show, "m.ui"));
    }, "Falcor's UI switch: there is no window here, so it is only remembered (default False).");
    defAliased(mogwai, "add_graph", "addGraph", &Mogwai::addGraph, "graph"_a);
    defAliased(mogwai, "remove_graph", "removeGraph", [](Mogwai& m, const py::object& graph) {
        m.removeGraph(graphName(graph, "removeGraph"));
    }, "graph"_a);
    defAliased(mogwai, "set_active_graph", "setActiveGraph", [](Mogwai& m, const py::object& graph) {
        m.setActiveGraph(graphName(graph, "setActiveGraph"));
    }, "graph"_a);
    defAliased(mogwai, "get_graph", "getGraph", &Mogwai::getGraph, "name"_a);
    for (const char* name : {"activeGraph", "active_graph"}) mogwai.def_property_readonly(name, &Mogwai::activeGraph);
    mogwai.def_property_readonly("graphs", &Mogwai::graphs);
    defAliased(mogwai, "render_frame", "renderFrame", &Mogwai::renderFrame);
    defAliased(mogwai, "resize_frame_buffer", "resizeFrameBuffer", &Mogwai::resizeFrameBuffer, "width"_a, "height"_a);
    mogwai.def_property_readonly("width", [](const Mogwai& m) { return m.frameDims().x; });
    mogwai.def_property_readonly("height", [](const Mogwai& m) { return m.frameDims().y; });
    for (const char* name : {"scenePath", "scene_path"}) mogwai.def_property_readonly(name, &Mogwai::scenePath);
    // What the importer warned about for the loaded scene (also logged): unmodelled features, no lights.
    for (const char* name : {"sceneWarnings", "scene_warnings"})
        mogwai.def_property_readonly(name, [](const Mogwai& m) {
            return m.scene() ? m.scene()->data().warnings : std::vector<std::string>{};
        });
    mogwai.def_property_readonly("clock", [](Mogwai& m) -> Clock& { return m.clock(); }, py::return_value_policy::reference_internal);
    for (const char* name : {"frameCapture", "frame_capture"})
        mogwai.def_property_readonly(name, [](const std::shared_ptr<Mogwai>& m) { return FrameCaptureView{m}; });
    mogwai.def_property_readonly("stats", &statisticsToPython, "Statistics of the last rendered frame.");
    mogwai.def_property_readonly("frames_rendered", &Mogwai::framesRendered);
    mogwai.def_property_readonly("device", &Mogwai::device);
    // Scene statistics for benchmarks and tests; None until a scene is loaded.
    const auto sceneStat = [](auto read) {
        return [read](const Mogwai& m) -> py::object { return m.scene() ? py::cast(read(*m.scene())) : py::none(); };
    };
    mogwai.def_property_readonly("scene_load_ms", sceneStat([](const Scene& s) { return s.loadMs(); }),
                                 "Host time of the last loadScene (import, presort, upload, BVH builds), ms.");
    mogwai.def_property_readonly("scene_blas_build_ms", sceneStat([](const Scene& s) { return s.blasBuildMs(); }),
                                 "The part of scene_load_ms spent building the bottom-level acceleration structures, ms.");
    mogwai.def_property_readonly("scene_triangle_count", sceneStat([](const Scene& s) { return s.triangleCount(); }),
                                 "Triangles of the scene's meshes (each mesh once, however often it is instanced).");
    mogwai.def_property_readonly("scene_box_crossings", sceneStat([](const Scene& s) { return s.boxCrossings(); }),
                                 "The mean number of triangle bounding boxes a random line through the scene's bounds crosses.");
    mogwai.def_property_readonly("scene_light_count", sceneStat([](const Scene& s) { return s.lightCount(); }),
                                 "Punctual lights plus emissive triangles (every instance's).");
}

void bindUtilities(py::module_& module) {
    module.def("read_exr", [](const std::string& path) {
        ImageRGBA image = readExr(path);
        py::bytes texels(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size() * sizeof(float));
        return py::make_tuple(image.width, image.height, texels);
    }, "path"_a, "Reads an EXR as (width, height, bytes): float32 RGBA, row-major, top row first.");
    // The benchmark averages independent half references into the reference it measures against:
    // that needs the inverse of read_exr, with the same layout.
    module.def("write_exr", [](const std::string& path, uint32_t width, uint32_t height, const py::bytes& texels) {
        const std::string data = texels;
        const size_t expected = size_t(width) * height * 4 * sizeof(float);
        if (width == 0 || height == 0 || data.size() != expected)
            throw std::invalid_argument("write_exr('" + path + "'): texels hold " + std::to_string(data.size()) +
                                        " bytes; expected width * height * 4 float32 = " + std::to_string(expected) +
                                        " for " + std::to_string(width) + "x" + std::to_string(height));
        ImageRGBA image{width, height, std::vector<float>(size_t(width) * height * 4)};
        std::memcpy(image.pixels.data(), data.data(), expected);
        writeExr(path, image);
    }, "path"_a, "width"_a, "height"_a, "texels"_a,
       "Writes float32 RGBA texels (row-major, top row first: what read_exr returns) as an EXR.");
    // Older Falcor scripts load pass libraries explicitly ("AccumulatePass.dll"); here types load
    // on demand, but the call stays valid and loads "<name>.so" from the plugin search path.
    auto loadLibrary = [](std::string name) {
        for (const char* suffix : {".dll", ".so"}) {
            size_t n = std::char_traits<char>::length(suffix);
            if (name.size() > n && name.compare(name.size() - n, n, suffix) == 0) name.resize(name.size() - n);
        }
        return PluginRegistry::instance().loadPluginLibrary(name);
    };
    module.def("load_render_pass_library", loadLibrary, "name"_a, "Loads a pass plugin; returns its path.");
    module.def("loadRenderPassLibrary", loadLibrary, "name"_a, "Loads a pass plugin; returns its path.");
    module.def("set_log_verbosity", [](int level) {
        if (level < 0 || level > 3) throw py::value_error(concat("log verbosity must be 0..3, got ", level));
        setLogVerbosity(static_cast<LogLevel>(level));
    }, "level"_a, "0 error, 1 warning, 2 info, 3 debug.");
}

} // namespace

void setCurrentDevice(const std::shared_ptr<Device>& device) {
    py::module_::import("falcor").attr(kDeviceAttribute) = py::cast(device);
}

std::shared_ptr<Device> currentDevice() {
    py::module_ falcor = py::module_::import("falcor");
    py::object current = py::getattr(falcor, kDeviceAttribute, py::none());
    if (!current.is_none()) return current.cast<std::shared_ptr<Device>>();
    std::shared_ptr<Device> device = Device::create(DeviceDesc{});
    setCurrentDevice(device);
    return device;
}

void runScriptFile(const std::string& path) {
    checkScriptFile(path);
    py::dict globals = py::module_::import("__main__").attr("__dict__");
    // A nested script sees its own __file__; the outer script's is back once it returns.
    py::object outerFile = globals.contains("__file__") ? py::object(globals["__file__"]) : py::object();
    globals["__file__"] = path;
    try {
        py::eval_file(path, globals);
    } catch (...) {
        if (outerFile) globals["__file__"] = outerFile;
        throw;
    }
    if (outerFile) globals["__file__"] = outerFile;
}

void bindFalcor(py::module_& module) {
    module.doc() = "VisCache's Falcor-compatible render-graph API.";
    // viscache errors become falcor.FalcorError (a RuntimeError) with their context message,
    // so a script's traceback shows the failing line and what went wrong.
    py::register_exception<Exception>(module, "FalcorError", PyExc_RuntimeError);
    module.attr(kDeviceAttribute) = py::none();
    bindDevice(module);
    bindFalcorScene(module);
    bindRenderGraph(module);
    bindRunner(module);
    bindUtilities(module);
}

} // namespace viscache
