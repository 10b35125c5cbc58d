// The only file that includes tinyobjloader.
#include "mlt/scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include "mlt/core/error.h"

namespace mlt {

namespace {

/// The first line of a tinyobjloader message, without its trailing newline.
std::string FirstLine(const std::string& text) {
    std::string line = text.substr(0, text.find('\n'));
    return line.empty() ? "cannot parse the file" : line;
}

/// Appends the triangles of `shape` to `mesh`, checking every vertex index.
void AppendTriangles(const tinyobj::shape_t& shape, size_t vertexCount,
                     const std::string& path, TriangleMesh* mesh) {
    std::string where = shape.name.empty() ? "" : "object '" + shape.name + "': ";
    const auto& ids = shape.mesh.indices;
    if (ids.size() % 3 != 0)
        throw InputError(path, "", where + "faces are not triangulated");
    for (const tinyobj::index_t& id : ids) {
        if (id.vertex_index < 0 || size_t(id.vertex_index) >= vertexCount)
            throw InputError(path, "",
                             where + "a face refers to vertex " +
                                 std::to_string(id.vertex_index + 1) +
                                 " but the file has " + std::to_string(vertexCount));
        mesh->indices.push_back(uint32_t(id.vertex_index));
    }
}

}  // namespace

TriangleMesh LoadObj(const std::string& path, const Transform& toWorld) {
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config))
        throw InputError(path, "", FirstLine(reader.Error()));

    const std::vector<tinyobj::real_t>& v = reader.GetAttrib().vertices;
    TriangleMesh mesh;
    mesh.positions.reserve(v.size() / 3);
    for (size_t i = 0; i + 2 < v.size(); i += 3)
        mesh.positions.push_back(toWorld.ApplyPoint(Vec3(v[i], v[i + 1], v[i + 2])));
    for (const tinyobj::shape_t& shape : reader.GetShapes())
        AppendTriangles(shape, mesh.positions.size(), path, &mesh);
    if (mesh.indices.empty()) throw InputError(path, "", "mesh has no triangles");

    if (toWorld.SwapsHandedness())
        for (size_t i = 0; i < mesh.indices.size(); i += 3)
            std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
    return mesh;
}

}  // namespace mlt
