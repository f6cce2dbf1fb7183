#pragma once
// Tangent frames for normal mapping (glTF 2.0 §3.7.2.1: without TANGENT, "client
// implementations SHOULD calculate tangents using default MikkTSpace algorithms").
#include "Scene/SceneData.h"

namespace viscache {

/// Fills mesh.tangents with MikkTSpace tangents (genTangSpaceDefault) from the positions,
/// normals and texture coordinate set `texCoordSet`, with w = ±1 so that
/// bitangent = w · cross(normal, tangent) points toward the image's +Y (decreasing v, the
/// direction glTF normal textures call up). MikkTSpace works on triangle corners; corners that
/// share a vertex but get different tangents (UV seams, mirrored halves) become separate
/// vertices, so the mesh's vertex arrays may grow. Corners whose tangent is undefined
/// (degenerate UVs) get a zero tangent, which the shaders read as "no normal mapping here".
void generateTangents(Mesh& mesh, uint32_t texCoordSet);

} // namespace viscache
