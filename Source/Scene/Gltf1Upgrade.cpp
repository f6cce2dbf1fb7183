#include "Scene/Gltf1Upgrade.h"
#include "Core/Error.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace viscache {
namespace {

using nlohmann::json;

constexpr uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
/// KHR_binary_glTF: the ID of the buffer that is the GLB's binary body.
const char* const kBinaryBufferId = "binary_glTF";
/// The top-level collections of glTF 1.0 that are objects keyed by ID (glTF 1.0 §5.17).
const char* const kCollections[] = {"accessors", "bufferViews", "buffers", "meshes", "nodes", "materials",
                                    "scenes",    "textures",    "images",  "samplers", "cameras"};

uint32_t readU32(const std::vector<uint8_t>& bytes, size_t offset) {
    uint32_t value = 0;
    std::memcpy(&value, bytes.data() + offset, 4);
    return value;
}

/// A JSON path element for an ID: `meshes["body"]`.
std::string keyed(const std::string& collection, const std::string& id) { return concat(collection, "[\"", id, "\"]"); }

/// What a JSON value is, for messages.
std::string describe(const json& value) {
    std::string text = value.dump();
    if (text.size() > 80) text = text.substr(0, 80) + "…";
    return text;
}

class Upgrader {
public:
    Upgrader(const json& root, std::string path, bool binary, uint64_t bodySize)
        : mIn(root), mPath(std::move(path)), mBinary(binary), mBodySize(bodySize) {}

    json run() {
        indexCollections();
        json out = json::object();
        out["asset"] = asset();
        upgradeBuffers(out);
        upgradeAccessors(out);
        upgradeImages(out);
        copyList(out, "samplers", [&](const std::string& id, const json& s) { return sampler(id, s); });
        copyList(out, "textures", [&](const std::string& id, const json& t) { return texture(id, t); });
        copyList(out, "materials", [&](const std::string& id, const json& m) { return material(id, m); });
        copyList(out, "meshes", [&](const std::string& id, const json& m) { return mesh(id, m); });
        copyList(out, "cameras", [&](const std::string& id, const json& c) { return camera(id, c); });
        upgradeNodes(out);
        copyList(out, "scenes", [&](const std::string& id, const json& s) { return scene(id, s); });
        if (mIn.contains("scene")) out["scene"] = reference("scenes", mIn["scene"], "scene");
        // Views made on demand (one per accessor, one per embedded image) come last.
        if (!mViews.empty()) out["bufferViews"] = mViews;
        noteDropped();
        return out;
    }

    std::vector<std::string> notes;

private:
    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throwError(mPath, ": ", field, ": ", what);
    }

    /// A top-level collection (an empty object when absent).
    const json& collection(const char* name) const {
        static const json kEmpty = json::object();
        const auto it = mIn.find(name);
        if (it == mIn.end()) return kEmpty;
        if (!it->is_object())
            fail(name, concat(describe(*it), "; expected an object keyed by ID, as glTF 1.0 has it"));
        return *it;
    }

    void indexCollections() {
        for (const char* name : kCollections) {
            std::map<std::string, size_t>& ids = mIds[name];
            for (const auto& [id, value] : collection(name).items()) {
                if (!value.is_object()) fail(keyed(name, id), concat(describe(value), "; expected an object"));
                ids.emplace(id, ids.size());
            }
        }
        // KHR_binary_glTF: the binary body is a GLB 2.0 BIN chunk, which only buffers[0] may use.
        if (mBinary && mIds["buffers"].count(kBinaryBufferId)) {
            std::map<std::string, size_t>& ids = mIds["buffers"];
            size_t next = 1;
            for (auto& [id, index] : ids) index = id == kBinaryBufferId ? 0 : next++;
        }
    }

    /// The 2.0 index of `id` in `collection_`; `field` names the 1.0 field that holds it.
    size_t reference(const char* collection_, const json& id, const std::string& field) const {
        if (!id.is_string()) fail(field, concat(describe(id), "; expected the ID (a string) of an entry of ", collection_));
        const auto& ids = mIds.at(collection_);
        const auto it = ids.find(id.get<std::string>());
        if (it == ids.end()) fail(field, concat("'", id.get<std::string>(), "' is not an ID in ", collection_));
        return it->second;
    }

    static const json* member(const json& object, const char* key) {
        const auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }

    uint64_t unsignedField(const json& object, const char* key, const std::string& owner, bool required,
                           uint64_t fallback = 0) const {
        const json* value = member(object, key);
        if (!value) {
            if (required) fail(concat(owner, ".", key), "missing; expected an integer >= 0");
            return fallback;
        }
        if (!value->is_number_unsigned()) fail(concat(owner, ".", key), concat(describe(*value), "; expected an integer >= 0"));
        return value->get<uint64_t>();
    }

    /// Copies `keys` that are present, unchanged (fields whose meaning 2.0 kept).
    static void copyFields(json& to, const json& from, std::initializer_list<const char*> keys) {
        for (const char* key : keys)
            if (const json* value = member(from, key)) to[key] = *value;
    }

    /// A 2.0 object with the 1.0 object's name, if it has one.
    static json named(const json& from) {
        json out = json::object();
        copyFields(out, from, {"name"});
        return out;
    }

    template <typename Convert>
    void copyList(json& out, const char* name, Convert convert) {
        const json& in = collection(name);
        if (in.empty()) return;
        json list = json::array();
        for (const auto& [id, value] : in.items()) list.push_back(convert(id, value));
        out[name] = std::move(list);
    }

    json asset() const {
        json asset = {{"version", "2.0"}, {"generator", "glTF 1.0 file read as glTF 2.0 by VisCache"}};
        if (const json* in = member(mIn, "asset"); in && in->is_object()) copyFields(asset, *in, {"copyright"});
        return asset;
    }

    void upgradeBuffers(json& out) {
        const json& in = collection("buffers");
        if (in.empty()) return;
        json list = json::array();
        list.get_ref<json::array_t&>().resize(in.size());
        for (const auto& [id, b] : in.items()) {
            const std::string owner = keyed("buffers", id);
            json buffer = named(b);
            if (const json* type = member(b, "type"); type && *type != "arraybuffer")
                fail(owner + ".type", concat(describe(*type), "; expected \"arraybuffer\""));
            if (mBinary && id == kBinaryBufferId) {
                buffer["byteLength"] = unsignedField(b, "byteLength", owner, false, mBodySize);
            } else {
                buffer["byteLength"] = unsignedField(b, "byteLength", owner, true);
                const json* uri = member(b, "uri");
                if (!uri || !uri->is_string()) fail(owner + ".uri", "missing or not a string; expected a file name or a data URI");
                buffer["uri"] = *uri;
            }
            list[mIds["buffers"].at(id)] = std::move(buffer);
        }
        out["buffers"] = std::move(list);
    }

    /// A 2.0 view of `length` bytes at `offset` into the 1.0 buffer view `viewId`.
    size_t makeView(const std::string& viewId, uint64_t offset, uint64_t length, uint64_t stride,
                    const std::string& field) {
        const json& view = collection("bufferViews").at(viewId);
        const std::string owner = keyed("bufferViews", viewId);
        const uint64_t viewOffset = unsignedField(view, "byteOffset", owner, false);
        const uint64_t viewLength = unsignedField(view, "byteLength", owner, false);
        if (offset > viewLength || length > viewLength - offset)
            fail(field, concat("bytes ", offset, " to ", offset + length, " of buffer view '", viewId, "', which has ",
                               viewLength, "; expected them inside it"));
        const json* buffer = member(view, "buffer");
        if (!buffer) fail(owner + ".buffer", "missing; expected the ID of a buffer");
        json result = {{"buffer", reference("buffers", *buffer, owner + ".buffer")},
                       {"byteOffset", viewOffset + offset},
                       {"byteLength", length}};
        if (stride) result["byteStride"] = stride;
        if (const json* target = member(view, "target")) result["target"] = *target;
        mViews.push_back(std::move(result));
        return mViews.size() - 1;
    }

    static uint64_t componentBytes(int64_t componentType) {
        switch (componentType) {
        case 5120: case 5121: return 1;
        case 5122: case 5123: return 2;
        case 5125: case 5126: return 4;
        default: return 0;
        }
    }
    static uint64_t componentsOf(const std::string& type) {
        static const std::map<std::string, uint64_t> kCounts = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                               {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
        const auto it = kCounts.find(type);
        return it == kCounts.end() ? 0 : it->second;
    }

    /// glTF 1.0 keeps the stride on the accessor, 2.0 on the buffer view: each accessor gets a
    /// view of its own that spans exactly the bytes it reads.
    void upgradeAccessors(json& out) {
        const json& in = collection("accessors");
        if (in.empty()) return;
        json list = json::array();
        for (const auto& [id, a] : in.items()) {
            const std::string owner = keyed("accessors", id);
            const json* componentType = member(a, "componentType");
            const uint64_t size = componentType && componentType->is_number_integer() ? componentBytes(componentType->get<int64_t>()) : 0;
            if (!size) fail(owner + ".componentType", concat(componentType ? describe(*componentType) : "missing",
                                                            "; expected 5120, 5121, 5122, 5123, 5125 or 5126"));
            const json* type = member(a, "type");
            const uint64_t components = type && type->is_string() ? componentsOf(type->get<std::string>()) : 0;
            if (!components) fail(owner + ".type", concat(type ? describe(*type) : "missing", "; expected SCALAR, VEC2-4 or MAT2-4"));
            const uint64_t count = unsignedField(a, "count", owner, true);
            if (count == 0) fail(owner + ".count", "0; expected at least 1");
            const uint64_t element = size * components;
            const uint64_t stride = unsignedField(a, "byteStride", owner, false);
            if (stride && stride < element)
                fail(owner + ".byteStride", concat(stride, "; expected 0 or at least the element size, ", element));
            const json* viewId = member(a, "bufferView");
            reference("bufferViews", viewId ? *viewId : json(), owner + ".bufferView");
            const uint64_t step = stride ? stride : element;
            if (count - 1 > (uint64_t(1) << 40) / step) fail(owner + ".count", concat(count, "; too large for its stride"));
            const uint64_t span = step * (count - 1) + element;
            const size_t view = makeView(viewId->get<std::string>(), unsignedField(a, "byteOffset", owner, true), span,
                                         stride && stride != element ? stride : 0, owner);
            json accessor = {{"bufferView", view}, {"componentType", *componentType}, {"count", count}, {"type", *type}};
            copyFields(accessor, a, {"name", "min", "max"});
            list.push_back(std::move(accessor));
        }
        out["accessors"] = std::move(list);
    }

    void upgradeImages(json& out) {
        const json& in = collection("images");
        if (in.empty()) return;
        json list = json::array();
        for (const auto& [id, i] : in.items()) {
            const std::string owner = keyed("images", id);
            json image = named(i);
            const json* extensions = member(i, "extensions");
            const json* binary = extensions && extensions->is_object() ? member(*extensions, "KHR_binary_glTF") : nullptr;
            if (binary && binary->is_object()) {
                const std::string field = owner + ".extensions.KHR_binary_glTF";
                const json* viewId = member(*binary, "bufferView");
                reference("bufferViews", viewId ? *viewId : json(), field + ".bufferView");
                const json& view = collection("bufferViews").at(viewId->get<std::string>());
                image["bufferView"] = makeView(viewId->get<std::string>(), 0,
                                               unsignedField(view, "byteLength", keyed("bufferViews", viewId->get<std::string>()), true),
                                               0, field);
                const json* mime = member(*binary, "mimeType");
                if (!mime || !mime->is_string()) fail(field + ".mimeType", "missing; expected image/png or image/jpeg");
                image["mimeType"] = *mime;
            } else {
                const json* uri = member(i, "uri");
                if (!uri || !uri->is_string()) fail(owner + ".uri", "missing or not a string; expected a file name or a data URI");
                image["uri"] = *uri;
            }
            list.push_back(std::move(image));
        }
        out["images"] = std::move(list);
    }

    static json sampler(const std::string&, const json& s) {
        json out = json::object();
        copyFields(out, s, {"name", "magFilter", "minFilter", "wrapS", "wrapT"});
        return out;
    }

    json texture(const std::string& id, const json& t) const {
        const std::string owner = keyed("textures", id);
        json out = named(t);
        const json* source = member(t, "source");
        out["source"] = reference("images", source ? *source : json(), owner + ".source");
        if (const json* s = member(t, "sampler")) out["sampler"] = reference("samplers", *s, owner + ".sampler");
        return out;
    }

    /// A material's parameter: the material's value, else its technique's default.
    const json* parameter(const json& m, const char* name) const {
        if (const json* values = member(m, "values"); values && values->is_object())
            if (const json* v = member(*values, name)) return v;
        const json* technique = member(m, "technique");
        if (!technique || !technique->is_string()) return nullptr;
        const json* techniques = member(mIn, "techniques");
        if (!techniques || !techniques->is_object()) return nullptr;
        const json* t = member(*techniques, technique->get<std::string>().c_str());
        const json* parameters = t && t->is_object() ? member(*t, "parameters") : nullptr;
        const json* p = parameters && parameters->is_object() ? member(*parameters, name) : nullptr;
        return p && p->is_object() ? member(*p, "value") : nullptr;
    }

    /// A colour parameter: a texture ID (`slot` gets {index}) or an RGB(A) array (`factor`).
    void colourParameter(const json* value, const std::string& field, json& slotOwner, const char* slot,
                         json& factorOwner, const char* factor, size_t factorSize) const {
        if (!value) return;
        if (value->is_string()) {
            slotOwner[slot] = {{"index", reference("textures", *value, field)}};
            return;
        }
        const bool rgb = value->is_array() && (value->size() == 3 || value->size() == 4) &&
                         std::all_of(value->begin(), value->end(), [](const json& c) { return c.is_number(); });
        if (!rgb) fail(field, concat(describe(*value), "; expected a texture ID or an RGB(A) array of numbers"));
        json colour = json::array();
        for (size_t c = 0; c < factorSize; ++c) colour.push_back(c < value->size() ? (*value)[c].get<double>() : 1.0);
        factorOwner[factor] = std::move(colour);
    }

    json material(const std::string& id, const json& m) {
        const std::string owner = keyed("materials", id);
        json source = m;
        std::string model = "technique";
        // KHR_materials_common puts the values and the lighting model in an extension.
        if (const json* extensions = member(m, "extensions"); extensions && extensions->is_object())
            if (const json* common = member(*extensions, "KHR_materials_common"); common && common->is_object()) {
                source = *common;
                if (const json* t = member(*common, "technique"); t && t->is_string()) model = t->get<std::string>();
                if (const json* d = member(*common, "doubleSided"); d && d->is_boolean()) source["doubleSided"] = *d;
            }
        json out = named(m);
        json pbr = {{"metallicFactor", 0.0}};
        const std::string values = owner + (model == "technique" ? ".values" : ".extensions.KHR_materials_common.values");
        if (model == "CONSTANT") {
            pbr["baseColorFactor"] = {0.0, 0.0, 0.0, 1.0};
        } else {
            colourParameter(parameter(source, "diffuse"), values + ".diffuse", pbr, "baseColorTexture", pbr,
                            "baseColorFactor", 4);
        }
        colourParameter(parameter(source, "emission"), values + ".emission", out, "emissiveTexture", out,
                        "emissiveFactor", 3);
        if (out.contains("emissiveTexture") && !out.contains("emissiveFactor")) out["emissiveFactor"] = {1.0, 1.0, 1.0};
        // 2.0 keeps emissiveFactor in [0, 1]; a brighter 1.0 emission keeps its value through
        // KHR_materials_emissive_strength.
        if (out.contains("emissiveFactor")) {
            json& e = out["emissiveFactor"];
            const double peak = std::max({e[0].get<double>(), e[1].get<double>(), e[2].get<double>()});
            if (peak > 1.0 && std::isfinite(peak)) {
                for (json& c : e) c = c.get<double>() / peak;
                out["extensions"]["KHR_materials_emissive_strength"] = {{"emissiveStrength", peak}};
            }
        }
        // Blinn-Phong exponent n → GGX α = sqrt(2 / (n + 2)) (Walter et al. 2007, §5.2), and glTF's
        // roughness is sqrt(α). Lambert and constant materials, and a technique without
        // shininess, are fully rough.
        double roughness = 1.0;
        if (model != "LAMBERT" && model != "CONSTANT")
            if (const json* n = parameter(source, "shininess")) {
                if (!n->is_number() || n->get<double>() < 0.0 || !std::isfinite(n->get<double>()))
                    fail(values + ".shininess", concat(describe(*n), "; expected a number >= 0"));
                roughness = std::sqrt(std::sqrt(2.0 / (n->get<double>() + 2.0)));
            }
        pbr["roughnessFactor"] = roughness;
        out["pbrMetallicRoughness"] = std::move(pbr);
        if (const json* d = member(source, "doubleSided"); d && d->is_boolean()) out["doubleSided"] = *d;
        if (const json* t = parameter(source, "transparency"); t && t->is_number() && t->get<double>() < 1.0)
            mTransparent.insert(id);
        if (const json* t = parameter(source, "transparent"); t && t->is_boolean() && t->get<bool>()) mTransparent.insert(id);
        return out;
    }

    json mesh(const std::string& id, const json& m) const {
        const std::string owner = keyed("meshes", id);
        json out = named(m);
        const json* primitives = member(m, "primitives");
        if (!primitives || !primitives->is_array()) fail(owner + ".primitives", "missing or not an array; expected an array of primitives");
        json list = json::array();
        for (size_t p = 0; p < primitives->size(); ++p) {
            const std::string field = concat(owner, ".primitives[", p, "]");
            const json& in = (*primitives)[p];
            if (!in.is_object()) fail(field, concat(describe(in), "; expected an object"));
            json primitive = json::object();
            copyFields(primitive, in, {"mode"});
            const json* attributes = member(in, "attributes");
            if (!attributes || !attributes->is_object()) fail(field + ".attributes", "missing or not an object; expected semantic → accessor ID");
            json outAttributes = json::object();
            for (const auto& [semantic, accessor] : attributes->items()) {
                const std::string name = attributeName(semantic);
                if (name.empty()) continue; // skinning
                outAttributes[name] = reference("accessors", accessor, concat(field, ".attributes.", semantic));
            }
            primitive["attributes"] = std::move(outAttributes);
            if (const json* indices = member(in, "indices")) primitive["indices"] = reference("accessors", *indices, field + ".indices");
            if (const json* material = member(in, "material"))
                primitive["material"] = reference("materials", *material, field + ".material");
            list.push_back(std::move(primitive));
        }
        out["primitives"] = std::move(list);
        return out;
    }

    /// glTF 1.0 semantics as 2.0 names them; JOINT and WEIGHT (skinning) are dropped, and one
    /// that 2.0 does not define becomes application-specific (a leading underscore, §3.7.2.1).
    static std::string attributeName(const std::string& semantic) {
        if (semantic == "JOINT" || semantic == "WEIGHT") return {};
        if (semantic == "COLOR") return "COLOR_0";
        for (const char* known : {"POSITION", "NORMAL", "TANGENT"})
            if (semantic == known) return semantic;
        for (const char* prefix : {"TEXCOORD_", "COLOR_"})
            if (semantic.rfind(prefix, 0) == 0 && semantic.size() > std::strlen(prefix) &&
                semantic.find_first_not_of("0123456789", std::strlen(prefix)) == std::string::npos)
                return semantic;
        return "_" + semantic;
    }

    json camera(const std::string&, const json& c) const {
        json out = json::object();
        copyFields(out, c, {"name", "type", "perspective", "orthographic"});
        return out;
    }

    /// A 1.0 node may hold several meshes, a 2.0 node one: the others go to child nodes
    /// appended after the file's own.
    void upgradeNodes(json& out) {
        const json& in = collection("nodes");
        if (in.empty()) return;
        json list = json::array();
        std::vector<json> extra;
        for (const auto& [id, n] : in.items()) {
            const std::string owner = keyed("nodes", id);
            json node = json::object();
            copyFields(node, n, {"name", "matrix", "translation", "rotation", "scale"});
            json children = json::array();
            if (const json* c = member(n, "children")) {
                if (!c->is_array()) fail(owner + ".children", concat(describe(*c), "; expected an array of node IDs"));
                for (size_t i = 0; i < c->size(); ++i)
                    children.push_back(reference("nodes", (*c)[i], concat(owner, ".children[", i, "]")));
            }
            if (const json* meshes = member(n, "meshes")) {
                if (!meshes->is_array()) fail(owner + ".meshes", concat(describe(*meshes), "; expected an array of mesh IDs"));
                for (size_t i = 0; i < meshes->size(); ++i) {
                    const size_t mesh = reference("meshes", (*meshes)[i], concat(owner, ".meshes[", i, "]"));
                    if (i == 0) {
                        node["mesh"] = mesh;
                    } else {
                        children.push_back(in.size() + extra.size());
                        extra.push_back({{"mesh", mesh}});
                    }
                }
            }
            if (!children.empty()) node["children"] = std::move(children);
            if (const json* c = member(n, "camera")) node["camera"] = reference("cameras", *c, owner + ".camera");
            if (member(n, "skin") || member(n, "jointName")) mSkinned = true;
            if (const json* e = member(n, "extensions"); e && e->is_object() && member(*e, "KHR_materials_common"))
                mLightNodes = true;
            list.push_back(std::move(node));
        }
        for (json& node : extra) list.push_back(std::move(node));
        out["nodes"] = std::move(list);
    }

    json scene(const std::string& id, const json& s) const {
        const std::string owner = keyed("scenes", id);
        json out = named(s);
        if (const json* nodes = member(s, "nodes")) {
            if (!nodes->is_array()) fail(owner + ".nodes", concat(describe(*nodes), "; expected an array of node IDs"));
            json list = json::array();
            for (size_t i = 0; i < nodes->size(); ++i)
                list.push_back(reference("nodes", (*nodes)[i], concat(owner, ".nodes[", i, "]")));
            out["nodes"] = std::move(list);
        }
        return out;
    }

    void noteDropped() {
        notes.push_back(concat(mPath, ": glTF 1.0, read as glTF 2.0: materials become metallic-roughness from their diffuse, "
                                      "emission and shininess values (metallic 0, roughness from the Blinn-Phong exponent); "
                                      "their techniques' shaders are not run"));
        std::vector<std::string> dropped;
        if (mIn.contains("animations") && !mIn["animations"].empty()) dropped.push_back("animations");
        if (mSkinned || (mIn.contains("skins") && !mIn["skins"].empty())) dropped.push_back("skins");
        if (mLightNodes) dropped.push_back("KHR_materials_common lights");
        if (!mTransparent.empty()) dropped.push_back(concat("transparency (", mTransparent.size(), " materials render opaque)"));
        if (const json* used = member(mIn, "extensionsUsed"); used && used->is_array())
            for (const json& e : *used)
                if (e.is_string() && e != "KHR_binary_glTF" && e != "KHR_materials_common")
                    dropped.push_back(concat("extension ", e.get<std::string>()));
        if (dropped.empty()) return;
        std::string list;
        for (const std::string& d : dropped) list += (list.empty() ? "" : ", ") + d;
        notes.push_back(concat(mPath, ": glTF 1.0 features not read: ", list));
    }

    const json& mIn;
    std::string mPath;
    bool mBinary;
    uint64_t mBodySize;
    std::map<std::string, std::map<std::string, size_t>> mIds;
    json mViews = json::array();
    std::set<std::string> mTransparent;
    bool mSkinned = false;
    bool mLightNodes = false;
};

void appendU32(std::vector<uint8_t>& out, uint32_t value) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(&value);
    out.insert(out.end(), p, p + 4);
}

/// A GLB 2.0 container (§4.4): header, JSON chunk padded with spaces, BIN chunk padded with zeros.
std::vector<uint8_t> glb2(const std::string& json, const uint8_t* body, size_t bodySize) {
    const size_t jsonPadded = (json.size() + 3) & ~size_t(3);
    const size_t binPadded = (bodySize + 3) & ~size_t(3);
    const size_t total = 12 + 8 + jsonPadded + (bodySize ? 8 + binPadded : 0);
    if (total >= (uint64_t(1) << 32)) throwError("the upgraded glTF 2.0 container would be ", total, " bytes; expected less than 4 GiB");
    std::vector<uint8_t> out;
    out.reserve(total);
    appendU32(out, kGlbMagic);
    appendU32(out, 2);
    appendU32(out, uint32_t(total));
    appendU32(out, uint32_t(jsonPadded));
    appendU32(out, kChunkJson);
    out.insert(out.end(), json.begin(), json.end());
    out.resize(out.size() + jsonPadded - json.size(), ' ');
    if (bodySize) {
        appendU32(out, uint32_t(binPadded));
        appendU32(out, kChunkBin);
        out.insert(out.end(), body, body + bodySize);
        out.resize(out.size() + binPadded - bodySize, 0);
    }
    return out;
}

} // namespace

bool isGltf1(const std::vector<uint8_t>& bytes, bool binary, const std::string& jsonText) {
    if (binary) return bytes.size() >= 8 && readU32(bytes, 4) == 1;
    const json root = json::parse(jsonText, nullptr, /*allow_exceptions*/ false);
    if (root.is_discarded() || !root.is_object()) return false;
    const auto asset = root.find("asset");
    if (asset != root.end() && asset->is_object() && asset->contains("version")) {
        const json& version = (*asset)["version"];
        if (version.is_number()) return version.get<double>() >= 1.0 && version.get<double>() < 2.0;
        if (version.is_string()) return version.get<std::string>().rfind("1.", 0) == 0 || version == "1";
    }
    for (const char* name : kCollections)
        if (root.contains(name) && root[name].is_object()) return true;
    return false;
}

Gltf1Upgrade upgradeGltf1(const std::vector<uint8_t>& bytes, bool binary, const std::string& jsonText, const std::string& path) {
    // GLB 1.0 (KHR_binary_glTF): magic, version 1, length, contentLength, contentFormat 0 (JSON),
    // then the JSON content, then the binary body up to `length`.
    const uint8_t* body = nullptr;
    uint64_t bodySize = 0;
    if (binary) {
        if (bytes.size() < 20) throwError(path, ": a glTF 1.0 binary of ", bytes.size(), " bytes; expected a 20-byte header at least");
        const uint64_t length = readU32(bytes, 8);
        if (length > bytes.size())
            throwError(path, ": a glTF 1.0 binary whose header says ", length, " bytes, but the file has ", bytes.size(),
                       "; expected the whole file (truncated?)");
        const uint64_t contentLength = readU32(bytes, 12);
        if (readU32(bytes, 16) != 0)
            throwError(path, ": glTF 1.0 binary contentFormat ", readU32(bytes, 16), "; expected 0 (JSON)");
        if (20 + contentLength > length)
            throwError(path, ": glTF 1.0 binary contentLength ", contentLength, " reaches past the file's ", length,
                       " bytes; expected the JSON content inside it");
        body = bytes.data() + 20 + contentLength;
        bodySize = length - 20 - contentLength;
    }
    const json root = json::parse(jsonText, nullptr, /*allow_exceptions*/ false);
    if (root.is_discarded() || !root.is_object())
        throwError(path, ": glTF 1.0 JSON that does not parse as an object; expected a glTF 1.0 document");

    Upgrader upgrader(root, path, binary, bodySize);
    Gltf1Upgrade result;
    result.json = upgrader.run().dump();
    result.notes = std::move(upgrader.notes);
    result.binary = binary;
    if (result.binary) result.bytes = glb2(result.json, body, bodySize);
    else result.bytes.assign(result.json.begin(), result.json.end());
    return result;
}

} // namespace viscache
