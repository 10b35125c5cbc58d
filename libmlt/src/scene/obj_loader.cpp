// The only file that includes tinyobjloader. The text is checked line by line first:
// tinyobjloader reads "nan", "inf", letters and missing coordinates as numbers (or 0)
// and wraps indices that overflow an int, so the errors would otherwise go unseen or
// name the wrong vertex.
#include "mlt/scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "mlt/core/error.h"
#include "mlt/io/input_file.h"

namespace mlt {

namespace {

/// The first line of a tinyobjloader message, without its trailing newline.
std::string FirstLine(const std::string& text) {
    std::string line = text.substr(0, text.find('\n'));
    return line.empty() ? "cannot parse the file" : line;
}

std::string ReadObjText(const std::string& path) {
    uint64_t bytes = 0;
    std::string problem = InputFileProblem(path, kMaxObjFileBytes, &bytes);
    if (!problem.empty()) throw InputError(path, "", "cannot open OBJ file: " + problem);
    std::ifstream in(path, std::ios::binary);
    std::string text(bytes, '\0');
    if (!in.read(&text[0], std::streamsize(bytes)))
        throw InputError(path, "", "cannot read OBJ file");
    return text;
}

/// What the line check learns: the line of each vertex, for later messages.
struct ObjLines {
    std::vector<size_t> vertexLine;
};

class LineChecker {
public:
    LineChecker(const std::string& path, ObjLines* out) : path_(path), out_(out) {}

    void Check(const std::string& line, size_t number) {
        line_ = number;
        std::istringstream in(line.substr(0, line.find('#')));  // without a comment
        std::string keyword;
        if (!(in >> keyword)) return;
        std::vector<std::string> tokens;
        for (std::string t; in >> t;) tokens.push_back(t);
        if (keyword == "v") Vertex(tokens);
        if (keyword == "f") Face(tokens);
    }

private:
    [[noreturn]] void Fail(const std::string& message) const {
        throw InputError(path_, "", "line " + std::to_string(line_) + ": " + message);
    }
    void Vertex(const std::vector<std::string>& tokens) {
        // x y z, x y z w, or x y z r g b (vertex colours).
        if (tokens.size() != 3 && tokens.size() != 4 && tokens.size() != 6)
            Fail("a vertex needs 3 coordinates, got " + std::to_string(tokens.size()) +
                 " values");
        for (const std::string& t : tokens) {
            char* end = nullptr;
            double x = std::strtod(t.c_str(), &end);
            if (end == t.c_str() || *end != '\0') Fail("'" + t + "' is not a number");
            if (!std::isfinite(x)) Fail("vertex coordinate '" + t + "' is not finite");
        }
        out_->vertexLine.push_back(line_);
    }
    void Face(const std::vector<std::string>& tokens) {
        if (tokens.size() < 3)
            Fail("a face needs 3 or more vertices, got " + std::to_string(tokens.size()));
        for (const std::string& t : tokens) {
            const std::string v = t.substr(0, t.find('/'));
            char* end = nullptr;
            errno = 0;
            long long i = std::strtoll(v.c_str(), &end, 10);
            if (end == v.c_str() || *end != '\0')
                Fail("'" + t + "' is not a vertex index");
            const size_t count = out_->vertexLine.size();
            if (errno == ERANGE || i == 0)
                Fail("vertex index " + v + " is out of range (indices start at 1)");
            // Negative indices count back from the last vertex read so far; positive
            // ones are checked against the whole file at the end.
            if (i < 0 && uint64_t(-i) > count)
                Fail("vertex index " + v + " is out of range; " + std::to_string(count) +
                     " vertices are defined before this line");
            if (i > 0 && uint64_t(i) > maxIndex_) {
                maxIndex_ = uint64_t(i);
                maxIndexLine_ = line_;
            }
        }
    }

public:
    void Finish() {
        const size_t count = out_->vertexLine.size();
        if (maxIndex_ <= count) return;
        line_ = maxIndexLine_;
        Fail("vertex index " + std::to_string(maxIndex_) +
             " is out of range; the file has " + std::to_string(count) + " vertices");
    }

private:
    uint64_t maxIndex_ = 0;
    size_t maxIndexLine_ = 0;

    const std::string& path_;
    ObjLines* out_;
    size_t line_ = 0;
};

ObjLines CheckLines(const std::string& text, const std::string& path) {
    ObjLines lines;
    LineChecker checker(path, &lines);
    std::istringstream in(text);
    size_t number = 0;
    for (std::string line; std::getline(in, line);) checker.Check(line, ++number);
    checker.Finish();
    return lines;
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

/// Fails unless the world position `p` of vertex `i` is within kMaxWorldCoordinate.
void CheckExtent(const Vec3& p, size_t i, const ObjLines& lines,
                 const std::string& path) {
    for (int a = 0; a < 3; ++a) {
        if (std::abs(p[a]) <= kMaxWorldCoordinate) continue;  // false for NaN too
        std::ostringstream os;
        os << "line " << lines.vertexLine[i] << ": vertex " << i + 1 << " lies at "
           << "xyz"[a] << " = " << p[a] << " in world space; coordinates must be within "
           << "+-" << kMaxWorldCoordinate;
        throw InputError(path, "", os.str());
    }
}

}  // namespace

TriangleMesh LoadObj(const std::string& path, const Transform& toWorld) {
    const std::string text = ReadObjText(path);
    const ObjLines lines = CheckLines(text, path);
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    // From the checked text, without material files (they are ignored anyway).
    if (!reader.ParseFromString(text, "", config))
        throw InputError(path, "", FirstLine(reader.Error()));

    const std::vector<tinyobj::real_t>& v = reader.GetAttrib().vertices;
    if (v.size() != 3 * lines.vertexLine.size())  // the two readers disagree
        throw InputError(path, "",
                         "cannot parse the vertices (" +
                             std::to_string(lines.vertexLine.size()) + " 'v' lines, " +
                             std::to_string(v.size() / 3) + " vertices read)");
    TriangleMesh mesh;
    mesh.positions.reserve(v.size() / 3);
    for (size_t i = 0; i + 2 < v.size(); i += 3) {
        mesh.positions.push_back(toWorld.ApplyPoint(Vec3(v[i], v[i + 1], v[i + 2])));
        CheckExtent(mesh.positions.back(), i / 3, lines, path);
    }
    for (const tinyobj::shape_t& shape : reader.GetShapes())
        AppendTriangles(shape, mesh.positions.size(), path, &mesh);
    if (mesh.indices.empty()) throw InputError(path, "", "mesh has no triangles");

    if (toWorld.SwapsHandedness())
        for (size_t i = 0; i < mesh.indices.size(); i += 3)
            std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
    return mesh;
}

}  // namespace mlt
