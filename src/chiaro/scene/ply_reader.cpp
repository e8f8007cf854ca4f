#include "chiaro/scene/ply_reader.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro {

namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Scalar> scalarType(std::string_view s) {
    if (s == "char" || s == "int8") return Scalar::Int8;
    if (s == "uchar" || s == "uint8") return Scalar::UInt8;
    if (s == "short" || s == "int16") return Scalar::Int16;
    if (s == "ushort" || s == "uint16") return Scalar::UInt16;
    if (s == "int" || s == "int32") return Scalar::Int32;
    if (s == "uint" || s == "uint32") return Scalar::UInt32;
    if (s == "float" || s == "float32") return Scalar::Float32;
    if (s == "double" || s == "float64") return Scalar::Float64;
    return std::nullopt;
}

std::size_t scalarBytes(Scalar t) {
    switch (t) {
    case Scalar::Int8:
    case Scalar::UInt8:
        return 1;
    case Scalar::Int16:
    case Scalar::UInt16:
        return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32:
        return 4;
    case Scalar::Float64:
        return 8;
    }
    return 8;
}

bool isFloat(Scalar t) {
    return t == Scalar::Float32 || t == Scalar::Float64;
}

struct Property {
    std::string name;
    Scalar type = Scalar::Float32; ///< of the value, or of a list's items
    bool list = false;
    Scalar countType = Scalar::UInt8;
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> w;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > start) w.push_back(line.substr(start, i - start));
    }
    return w;
}

// The body, read value by value, with the position for error messages.
class Body {
  public:
    Body(const std::string& source, std::string_view data, std::size_t offset, Format format,
         std::size_t headerLines)
        : m_source(source), m_data(data), m_pos(offset), m_format(format), m_line(headerLines) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw IoError(m_source, m_format == Format::Ascii
                                    ? fmt::format("{} (line {})", what, m_line + 1)
                                    : fmt::format("{} (byte {})", what, m_pos));
    }
    std::size_t remaining() const { return m_data.size() - m_pos; }

    /// The next value, converted to double (exact for every PLY integer type).
    double value(Scalar t, const char* what) {
        return m_format == Format::Ascii ? asciiValue(t, what) : binaryValue(t, what);
    }
    /// A list's item count or a vertex index: a whole number >= 0.
    std::uint64_t whole(Scalar t, const char* what) {
        const double v = value(t, what);
        if (!(v >= 0) || v != std::floor(v))
            fail(fmt::format("{} must be a whole number >= 0 (got {})", what, v));
        return std::uint64_t(v);
    }

  private:
    double binaryValue(Scalar t, const char* what) {
        const std::size_t n = scalarBytes(t);
        if (remaining() < n) fail(fmt::format("the file ends inside {}", what));
        unsigned char b[8];
        std::memcpy(b, m_data.data() + m_pos, n);
        m_pos += n;
        if ((m_format == Format::BinaryBig) != (std::endian::native == std::endian::big))
            std::reverse(b, b + n);
        switch (t) {
        case Scalar::Int8:
            return double(std::int8_t(b[0]));
        case Scalar::UInt8:
            return double(b[0]);
        case Scalar::Int16: {
            std::int16_t v;
            std::memcpy(&v, b, 2);
            return v;
        }
        case Scalar::UInt16: {
            std::uint16_t v;
            std::memcpy(&v, b, 2);
            return v;
        }
        case Scalar::Int32: {
            std::int32_t v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case Scalar::UInt32: {
            std::uint32_t v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case Scalar::Float32: {
            float v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case Scalar::Float64: {
            double v;
            std::memcpy(&v, b, 8);
            return v;
        }
        }
        return 0;
    }

    double asciiValue(Scalar t, const char* what) {
        // A NUL byte is neither space nor part of a token: it ends the token and is then
        // "not a number", so a binary file read as ASCII fails instead of looping.
        auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
        while (m_pos < m_data.size() && space(m_data[m_pos])) {
            if (m_data[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
        const std::size_t start = m_pos;
        while (m_pos < m_data.size() && !space(m_data[m_pos]) && m_data[m_pos] != '\0') ++m_pos;
        if (m_pos == start && m_pos < m_data.size())
            fail(fmt::format("a NUL byte where {} should be", what));
        if (m_pos == start) fail(fmt::format("the file ends before {}", what));
        const char* first = m_data.data() + start;
        const char* last = m_data.data() + m_pos;
        const std::string_view token(first, std::size_t(last - first));
        if (isFloat(t)) {
            double v = 0;
            const auto r = std::from_chars(first, last, v);
            if (r.ec == std::errc() && r.ptr == last) return v;
            // from_chars has no "inf"/"nan" spellings with a sign on every library; strtod does.
            const std::string copy(token);
            char* end = nullptr;
            v = std::strtod(copy.c_str(), &end);
            if (end == copy.c_str() + copy.size()) return v;
        } else {
            long long v = 0;
            const auto r = std::from_chars(first, last, v);
            if (r.ec == std::errc() && r.ptr == last) return double(v);
        }
        fail(fmt::format("'{}' is not a number ({})", token.substr(0, 32), what));
    }

    const std::string& m_source;
    std::string_view m_data;
    std::size_t m_pos;
    Format m_format;
    std::size_t m_line;
};

std::string readFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path.string(), "cannot open");
    std::string data;
    in.seekg(0, std::ios::end);
    const auto size = in.tellg();
    if (size < 0) throw IoError(path.string(), "cannot read");
    data.resize(std::size_t(size));
    in.seekg(0);
    in.read(data.data(), std::streamsize(data.size()));
    if (!in) throw IoError(path.string(), "cannot read");
    return data;
}

} // namespace

Mesh readPly(const std::filesystem::path& path, std::size_t maxTriangles, PlyReport* reportOut,
             PlyVertexProperties* extra) {
    const std::string source = path.string();
    auto fail = [&](const std::string& what) { throw IoError(source, what); };
    const std::string data = readFile(path);
    if (data.rfind("ply\n", 0) != 0 && data.rfind("ply\r\n", 0) != 0)
        fail("not a PLY file (it does not start with 'ply')");

    // The header: lines up to end_header.
    std::optional<Format> format;
    std::vector<Element> elements;
    std::size_t pos = 0, lines = 0, body = std::string::npos;
    std::vector<std::string> comments;
    while (pos < data.size()) {
        const std::size_t eol = data.find('\n', pos);
        if (eol == std::string::npos) break;
        const std::string_view line(data.data() + pos, eol - pos);
        pos = eol + 1;
        ++lines;
        const std::vector<std::string_view> w = words(line);
        auto bad = [&](const std::string& what) {
            fail(fmt::format("header line {}: {}", lines, what));
        };
        if (w.empty() || lines == 1) continue; // "ply"
        if (w[0] == "end_header") {
            body = pos;
            break;
        }
        if (w[0] == "comment") {
            const std::size_t at = line.find("comment") + 7;
            std::string_view text = line.substr(std::min(line.size(), at + 1));
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            comments.emplace_back(text);
            continue;
        }
        if (w[0] == "obj_info") continue;
        if (w[0] == "format") {
            if (w.size() != 3 || w[2] != "1.0") bad("expected 'format TYPE 1.0'");
            if (w[1] == "ascii")
                format = Format::Ascii;
            else if (w[1] == "binary_little_endian")
                format = Format::BinaryLittle;
            else if (w[1] == "binary_big_endian")
                format = Format::BinaryBig;
            else
                bad(fmt::format("unknown format '{}'", w[1]));
        } else if (w[0] == "element") {
            std::uint64_t count = 0;
            if (w.size() != 3 ||
                std::from_chars(w[2].data(), w[2].data() + w[2].size(), count).ptr !=
                    w[2].data() + w[2].size())
                bad("expected 'element NAME COUNT'");
            elements.push_back({std::string(w[1]), count, {}});
        } else if (w[0] == "property") {
            if (elements.empty()) bad("a property before any element");
            Property p;
            if (w.size() == 5 && w[1] == "list") {
                const auto c = scalarType(w[2]), t = scalarType(w[3]);
                if (!c || !t || isFloat(*c)) bad("expected 'property list COUNT_TYPE TYPE NAME'");
                p = {std::string(w[4]), *t, true, *c};
            } else if (w.size() == 3 && scalarType(w[1])) {
                p = {std::string(w[2]), *scalarType(w[1]), false, Scalar::UInt8};
            } else {
                bad(fmt::format("cannot read the property '{}'", line.substr(0, 60)));
            }
            elements.back().properties.push_back(p);
        } else {
            bad(fmt::format("unknown keyword '{}'", w[0].substr(0, 32)));
        }
    }
    if (body == std::string::npos) fail("the header has no end_header line");
    if (!format) fail("the header has no format line");

    PlyReport report;
    report.binary = *format != Format::Ascii;
    report.comments = std::move(comments);
    Body in(source, data, body, *format, lines);
    Mesh mesh;
    std::vector<std::uint32_t> faceIndices; // triangles, checked against the vertex count below
    std::size_t faceNumber = 0;
    bool sawVertices = false;
    for (const Element& e : elements) {
        // Every entry needs at least this many bytes (ASCII: a digit and a separator per
        // value), so a count the rest of the file cannot hold is refused before allocating.
        std::size_t minBytes = 0;
        for (const Property& p : e.properties)
            minBytes += report.binary ? scalarBytes(p.list ? p.countType : p.type) : 2;
        if (minBytes > 0 && e.count > in.remaining() / minBytes)
            in.fail(fmt::format("element '{}' declares {} entries; the file has room for at "
                                "most {}",
                                e.name, e.count, in.remaining() / minBytes));
        const bool isVertex = e.name == "vertex", isFace = e.name == "face";
        if (e.properties.empty() && !isVertex) continue; // entries of nothing: nothing to read
        int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1, ilist = -1;
        // The positions of extra->prefix 0, 1, ..., then of extra->names (−1: absent).
        std::vector<int> iextra;
        const auto scalarNamed = [&](const std::string& name) {
            int at = -1;
            for (int i = 0; i < int(e.properties.size()); ++i)
                if (!e.properties[std::size_t(i)].list && e.properties[std::size_t(i)].name == name)
                    at = i;
            return at;
        };
        if (isVertex && extra) {
            if (!extra->prefix.empty())
                for (int at;
                     (at = scalarNamed(extra->prefix + std::to_string(iextra.size()))) >= 0;)
                    iextra.push_back(at);
            extra->present.clear();
            extra->integer.clear();
            for (const std::string& name : extra->names) {
                iextra.push_back(scalarNamed(name));
                extra->present.push_back(iextra.back() >= 0);
                extra->integer.push_back(iextra.back() >= 0 &&
                                         !isFloat(e.properties[std::size_t(iextra.back())].type));
            }
        }
        for (int i = 0; i < int(e.properties.size()); ++i) {
            const Property& p = e.properties[std::size_t(i)];
            const std::string& n = p.name;
            if (isVertex && !p.list) {
                if (n == "x") ix = i;
                if (n == "y") iy = i;
                if (n == "z") iz = i;
                if (n == "nx") inx = i;
                if (n == "ny") iny = i;
                if (n == "nz") inz = i;
                if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") iu = i;
                if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") iv = i;
            }
            if (isFace && p.list && (n == "vertex_indices" || n == "vertex_index")) ilist = i;
        }
        if (isVertex) {
            if (ix < 0 || iy < 0 || iz < 0) fail("the vertex element has no x, y and z");
            if (e.count > std::uint64_t(UINT32_MAX))
                fail(fmt::format("{} vertices: more than 32-bit indices address", e.count));
            sawVertices = true;
            mesh.positions.resize(std::size_t(e.count));
            if (inx >= 0 && iny >= 0 && inz >= 0) mesh.normals.resize(std::size_t(e.count));
            if (iu >= 0 && iv >= 0) mesh.uvs.resize(std::size_t(e.count));
            if (extra) {
                extra->count = int(iextra.size());
                extra->values.assign(std::size_t(e.count) * iextra.size(), 0.0f);
            }
        }
        if (isFace && ilist < 0) fail("the face element has no vertex_indices list");
        std::vector<double> row(e.properties.size());
        std::vector<std::uint32_t> polygon;
        for (std::uint64_t k = 0; k < e.count; ++k) {
            for (std::size_t i = 0; i < e.properties.size(); ++i) {
                const Property& p = e.properties[i];
                if (!p.list) {
                    row[i] = in.value(p.type, "a value");
                    continue;
                }
                const std::uint64_t n = in.whole(p.countType, "a list's length");
                const std::size_t itemBytes = report.binary ? scalarBytes(p.type) : 2;
                if (n > in.remaining() / itemBytes)
                    in.fail(
                        fmt::format("a list of {} items is longer than the rest of the file", n));
                const bool indices = isFace && int(i) == ilist;
                if (indices) polygon.clear();
                for (std::uint64_t j = 0; j < n; ++j) {
                    if (!indices) {
                        in.value(p.type, "a list item");
                        continue;
                    }
                    const std::uint64_t index = in.whole(p.type, "a vertex index");
                    if (index > UINT32_MAX)
                        in.fail(fmt::format("vertex index {} is out of range", index));
                    polygon.push_back(std::uint32_t(index));
                }
            }
            if (isVertex) {
                const std::size_t v = std::size_t(k);
                mesh.positions[v] =
                    glm::vec3(row[std::size_t(ix)], row[std::size_t(iy)], row[std::size_t(iz)]);
                if (mesh.hasNormals()) {
                    const glm::vec3 n(row[std::size_t(inx)], row[std::size_t(iny)],
                                      row[std::size_t(inz)]);
                    const float l = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
                    mesh.normals[v] = l > 0 && std::isfinite(l) ? n / l : glm::vec3(0.0f);
                }
                if (mesh.hasUvs())
                    mesh.uvs[v] = glm::vec2(row[std::size_t(iu)], row[std::size_t(iv)]);
                for (std::size_t j = 0; j < iextra.size(); ++j)
                    if (iextra[j] >= 0)
                        extra->values[v * iextra.size() + j] = float(row[std::size_t(iextra[j])]);
            }
            if (isFace) {
                ++faceNumber;
                if (polygon.size() < 3) {
                    ++report.smallFaces;
                    continue;
                }
                if (polygon.size() > 3) ++report.polygons;
                if (faceIndices.size() / 3 + (polygon.size() - 2) > maxTriangles)
                    fail(fmt::format("more than {} triangles (the limit)", maxTriangles));
                for (std::size_t j = 1; j + 1 < polygon.size(); ++j)
                    faceIndices.insert(faceIndices.end(), {polygon[0], polygon[j], polygon[j + 1]});
            }
        }
    }
    if (!sawVertices) fail("the file has no vertex element");
    report.faces = faceNumber;
    const std::size_t vertices = mesh.positions.size();
    for (std::size_t i = 0; i < faceIndices.size(); ++i)
        if (faceIndices[i] >= vertices)
            fail(fmt::format("a face refers to vertex {}, but there are {} vertices",
                             faceIndices[i], vertices));
    mesh.triangles.resize(faceIndices.size() / 3);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        mesh.triangles[t] = {faceIndices[3 * t], faceIndices[3 * t + 1], faceIndices[3 * t + 2]};
    if (reportOut) *reportOut = report;
    return mesh;
}

} // namespace chiaro
