// PLY and STL through OpenMesh's readers (the only file that sees OpenMesh's IO). OpenMesh can
// return success on a partial read, throw out of read_mesh, and hang or crash on headers it does
// not expect, so: the header is checked against the format's grammar and its declared counts
// against the file size before reading, exceptions are caught, and the result is checked against
// the declared counts after. (OFF has its own reader, mesh_off.cpp: OpenMesh's hangs on
// malformed bodies.)
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "mesh_loading.h"
#include "stone/error.h"

namespace stone {

namespace {

using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

struct DeclaredCounts {
    std::size_t vertices = 0;
    std::size_t faces = 0;
    bool known = false;
};

bool ply_scalar_type(const std::string& t) {
    static const char* kTypes[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                   "float", "double", "int8",    "uint8",  "int16", "uint16",
                                   "int32", "uint32", "float32", "float64"};
    for (const char* k : kTypes)
        if (t == k) return true;
    return false;
}

// OpenMesh's PLY reader hangs or crashes on headers it does not expect (unknown property types,
// a non-numeric count, a property before any element: all found by fuzzing), so the header must
// follow the PLY grammar before it sees the file:
//   ply / format ascii|binary_little_endian|binary_big_endian 1.0 / comment ... / obj_info ... /
//   element NAME COUNT / property TYPE NAME / property list TYPE TYPE NAME / end_header
// (other lines are taken as free-text comments).
void check_ply_header_line(const std::string& line, int number, bool& inElement,
                           const std::string& path) {
    const auto fail = [&](const std::string& why) {
        throw Error(path + ": PLY header line " + std::to_string(number) + ": " + why);
    };
    for (unsigned char c : line)
        if ((c < 0x20 && c != '\r' && c != '\t') || c >= 0x7F) fail("holds binary data");
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string word; in >> word;) w.push_back(word);
    if (number == 1) {
        if (w.size() != 1 || w[0] != "ply") fail("the file must start with 'ply'");
        return;
    }
    // OpenMesh loops forever without a format line (fuzzing): it must come second.
    if (number == 2 && (w.empty() || w[0] != "format")) fail("expected the format line second");
    if (w.empty()) fail("empty line");
    const std::string& k = w[0];
    if (k == "comment" || k == "obj_info") return;
    if (k == "format") {
        if (w.size() != 3 || w[2] != "1.0" ||
            (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
            fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
    } else if (k == "element") {
        if (w.size() != 3 || w[2].find_first_not_of("0123456789") != std::string::npos)
            fail("expected 'element NAME COUNT'");
        inElement = true;
    } else if (k == "property") {
        if (!inElement) fail("a property before any element");
        const bool ok = w.size() >= 2 && w[1] == "list"
                            ? w.size() == 5 && ply_scalar_type(w[2]) && ply_scalar_type(w[3])
                            : w.size() == 3 && ply_scalar_type(w[1]);
        if (!ok) fail("expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
    } else if (k == "end_header") {
        if (w.size() != 1) fail("expected 'end_header' alone");
    } else {
        // Any other line is free text: some exporters (Blender 2.4) write one without
        // "comment". OpenMesh reads the header word by word, not line by line, so a keyword
        // inside such a line would act ("x property ..." with no element crashes it: fuzzing).
        for (const std::string& word : w)
            if (word == "element" || word == "property" || word == "end_header" || word == "format")
                fail("'" + word + "' inside a line that starts with '" + k + "'");
    }
}

// Reads the element counts a PLY header declares, or a binary STL's triangle count.
DeclaredCounts declared_counts(const std::string& ext, const std::string& data,
                               const std::string& path) {
    DeclaredCounts d;
    if (ext == "ply") {
        std::istringstream in(data.substr(0, std::min<std::size_t>(data.size(), 65536)));
        std::string line;
        bool sawEnd = false;
        int number = 0;
        bool inElement = false;
        while (std::getline(in, line)) {
            check_ply_header_line(line, ++number, inElement, path);
            std::istringstream words(line);
            std::string a, b;
            long long n = -1;
            words >> a >> b >> n;
            if (a == "element" && b == "vertex") d.vertices = std::size_t(std::max(n, 0LL));
            if (a == "element" && b == "face") d.faces = std::size_t(std::max(n, 0LL));
            // Exactly "end_header": OpenMesh reads on forever past "end_headerXYZ" (fuzzing).
            if (a == "end_header" && b.empty()) {
                sawEnd = true;
                break;
            }
        }
        if (!sawEnd) throw Error(path + ": PLY header has no end_header line");
        d.known = true;
    } else if (ext == "stl" && data.size() >= 84 && data.compare(0, 5, "solid") != 0) {
        std::uint32_t n = 0;
        std::memcpy(&n, data.data() + 80, 4);
        d.faces = n;
        d.known = true;
        if (84 + std::uint64_t(n) * 50 > data.size())
            throw Error(path + ": binary STL declares " + std::to_string(n) +
                        " triangles but holds only " + std::to_string((data.size() - 84) / 50));
    }
    if (d.known) check_declared_counts(d.vertices, d.faces, data.size(), path);
    return d;
}

}  // namespace

LoadedMesh load_with_openmesh(const std::string& path, const std::string& data) {
    const std::string ext = path.substr(path.find_last_of('.') + 1);
    std::string lower = ext;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    const DeclaredCounts declared = declared_counts(lower, data, path);

    OmMesh om;
    OpenMesh::IO::Options options;
    omerr().disable();
    omlog().disable();
    bool ok = false;
    try {
        ok = OpenMesh::IO::read_mesh(om, path, options);
    } catch (const std::exception& e) {
        throw Error(path + ": the " + lower + " reader failed (" + e.what() + ")");
    }
    if (!ok) throw Error(path + ": not a readable " + lower + " file");

    LoadedMesh result;
    if (declared.known && declared.vertices > 0 && om.n_vertices() < declared.vertices)
        throw Error(path + ": header declares " + std::to_string(declared.vertices) +
                    " vertices but only " + std::to_string(om.n_vertices()) +
                    " could be read (truncated or malformed file)");
    if (declared.known && om.n_faces() < declared.faces)
        result.warnings.push_back(path + ": " + std::to_string(declared.faces - om.n_faces()) +
                                  " of " + std::to_string(declared.faces) +
                                  " declared faces could not be read (malformed or non-manifold)");

    std::vector<glm::vec3> positions(om.n_vertices());
    for (const auto vh : om.vertices()) {
        const auto p = om.point(vh);
        positions[vh.idx()] = glm::vec3(p[0], p[1], p[2]);
    }
    std::vector<std::vector<std::uint32_t>> faces;
    faces.reserve(om.n_faces());
    for (const auto fh : om.faces()) {
        std::vector<std::uint32_t>& ids = faces.emplace_back();
        for (const auto vh : om.fv_range(fh)) ids.push_back(std::uint32_t(vh.idx()));
    }
    build_mesh_from_polygons(positions, faces, path, result);
    return result;
}

}  // namespace stone
