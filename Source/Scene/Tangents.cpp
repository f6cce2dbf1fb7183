#include "Scene/Tangents.h"

#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

extern "C" {
#include "mikktspace.h"
}

namespace viscache {

namespace {

/// The mesh as MikkTSpace sees it: triangles of corners, one tangent out per corner.
struct MikkMesh {
    const Mesh* mesh;
    uint32_t texCoordSet;
    std::vector<vec4> cornerTangents;

    uint32_t vertex(int face, int corner) const { return mesh->indices[size_t(face) * 3 + size_t(corner)]; }
};

MikkMesh& of(const SMikkTSpaceContext* context) { return *static_cast<MikkMesh*>(context->m_pUserData); }

int faceCount(const SMikkTSpaceContext* c) { return int(of(c).mesh->indices.size() / 3); }
int cornersOfFace(const SMikkTSpaceContext*, const int) { return 3; }
void position(const SMikkTSpaceContext* c, float out[], const int face, const int corner) {
    const vec3 p = of(c).mesh->positions[of(c).vertex(face, corner)];
    out[0] = p.x, out[1] = p.y, out[2] = p.z;
}
void normal(const SMikkTSpaceContext* c, float out[], const int face, const int corner) {
    const vec3 n = of(c).mesh->normals[of(c).vertex(face, corner)];
    out[0] = n.x, out[1] = n.y, out[2] = n.z;
}
void texCoord(const SMikkTSpaceContext* c, float out[], const int face, const int corner) {
    const MikkMesh& m = of(c);
    const std::vector<vec2>& set = m.mesh->texCoords[m.texCoordSet];
    const uint32_t v = m.vertex(face, corner);
    const vec2 uv = v < set.size() ? set[v] : vec2(0.0f);
    // MikkTSpace's bitangent follows increasing t; glTF's normal-texture +Y is image-up, which
    // is decreasing v (v runs down the image, §3.8.4).
    out[0] = uv.x, out[1] = 1.0f - uv.y;
}
void setTangent(const SMikkTSpaceContext* c, const float tangent[], const float sign, const int face, const int corner) {
    vec4 t(tangent[0], tangent[1], tangent[2], sign < 0.0f ? -1.0f : 1.0f);
    const float length = std::sqrt(t.x * t.x + t.y * t.y + t.z * t.z);
    if (!(length > 0.0f) || !std::isfinite(length)) t = vec4(0.0f, 0.0f, 0.0f, 1.0f);
    else t = vec4(vec3(t) / length, t.w);
    of(c).cornerTangents[size_t(face) * 3 + size_t(corner)] = t;
}

} // namespace

void generateTangents(Mesh& mesh, uint32_t texCoordSet) {
    MikkMesh mikk{&mesh, texCoordSet, std::vector<vec4>(mesh.indices.size(), vec4(0.0f, 0.0f, 0.0f, 1.0f))};
    SMikkTSpaceInterface callbacks{};
    callbacks.m_getNumFaces = faceCount;
    callbacks.m_getNumVerticesOfFace = cornersOfFace;
    callbacks.m_getPosition = position;
    callbacks.m_getNormal = normal;
    callbacks.m_getTexCoord = texCoord;
    callbacks.m_setTSpaceBasic = setTangent;
    SMikkTSpaceContext context{&callbacks, &mikk};
    if (!mesh.indices.empty()) genTangSpaceDefault(&context);

    // Weld: a corner reuses its vertex while every corner of that vertex has the same tangent;
    // a different tangent at the same vertex makes a copy of the vertex.
    const size_t originalCount = mesh.positions.size();
    std::vector<vec4> tangents(originalCount, vec4(0.0f));
    std::vector<bool> assigned(originalCount, false);
    std::map<std::tuple<uint32_t, float, float, float, float>, uint32_t> copies;
    for (size_t corner = 0; corner < mesh.indices.size(); ++corner) {
        const uint32_t v = mesh.indices[corner];
        const vec4 t = mikk.cornerTangents[corner];
        if (!assigned[v]) {
            tangents[v] = t;
            assigned[v] = true;
            continue;
        }
        if (std::memcmp(&tangents[v], &t, sizeof(vec4)) == 0) continue;
        const auto key = std::make_tuple(v, t.x, t.y, t.z, t.w);
        const auto found = copies.find(key);
        if (found != copies.end()) {
            mesh.indices[corner] = found->second;
            continue;
        }
        const uint32_t copy = uint32_t(mesh.positions.size());
        mesh.positions.push_back(mesh.positions[v]);
        mesh.normals.push_back(mesh.normals[v]);
        for (std::vector<vec2>& set : mesh.texCoords)
            if (!set.empty()) set.push_back(set[v]);
        tangents.push_back(t);
        copies.emplace(key, copy);
        mesh.indices[corner] = copy;
    }
    mesh.tangents = std::move(tangents);
}

} // namespace viscache
