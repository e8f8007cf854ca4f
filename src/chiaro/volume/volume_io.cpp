#include "chiaro/volume/volume_io.h"

#include "chiaro/core/error.h"
#include "chiaro/core/input_file.h"
#include "chiaro/core/parallel.h"
#include "chiaro/io/atomic_file.h"
#include "chiaro/volume/dicom.h"
#include "chiaro/volume/json_problem.h"
#include "chiaro/volume/openvdb_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sys/mman.h>
#include <unistd.h>
#include <zlib.h>

namespace fs = std::filesystem;

namespace chiaro {

namespace {

// A volume's file may not claim more than this many samples (16 GiB of float32): a
// corrupted `sizes` must not make the reader allocate the machine's memory.
constexpr std::uint64_t kMaxVoxels = std::uint64_t(1) << 32;
// Headers and sidecars are small; a "header" past this is not one.
constexpr std::uint64_t kMaxHeaderBytes = 1 << 20;

enum class Encoding { Raw, Gzip, Ascii, Hex };

using VolumeSamples = decltype(Volume::values);

/// What a header says about the samples: shared by NRRD and the JSON sidecar.
struct SampleLayout {
    glm::ivec3 size{0};
    VoxelType type = VoxelType::Float32;
    Encoding encoding = Encoding::Raw;
    bool bigEndian = false;
    long long byteSkip = 0; ///< −1: the data is the last bytes of the file (raw only)
    long long lineSkip = 0;
    std::size_t count() const { return std::size_t(size.x) * size.y * size.z; }
    std::size_t bytes() const { return count() * voxelBytes(type); }
};

std::string trim(std::string_view s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string_view::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return std::string(s.substr(b, e - b + 1));
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::optional<VoxelType> typeFromName(const std::string& name) {
    static const std::map<std::string, VoxelType> names = {
        {"signed char", VoxelType::Int8},
        {"int8", VoxelType::Int8},
        {"int8_t", VoxelType::Int8},
        {"uchar", VoxelType::UInt8},
        {"unsigned char", VoxelType::UInt8},
        {"uint8", VoxelType::UInt8},
        {"uint8_t", VoxelType::UInt8},
        {"short", VoxelType::Int16},
        {"short int", VoxelType::Int16},
        {"signed short", VoxelType::Int16},
        {"signed short int", VoxelType::Int16},
        {"int16", VoxelType::Int16},
        {"int16_t", VoxelType::Int16},
        {"ushort", VoxelType::UInt16},
        {"unsigned short", VoxelType::UInt16},
        {"unsigned short int", VoxelType::UInt16},
        {"uint16", VoxelType::UInt16},
        {"uint16_t", VoxelType::UInt16},
        {"int", VoxelType::Int32},
        {"signed int", VoxelType::Int32},
        {"int32", VoxelType::Int32},
        {"int32_t", VoxelType::Int32},
        {"uint", VoxelType::UInt32},
        {"unsigned int", VoxelType::UInt32},
        {"uint32", VoxelType::UInt32},
        {"uint32_t", VoxelType::UInt32},
        {"longlong", VoxelType::Int64},
        {"long long", VoxelType::Int64},
        {"long long int", VoxelType::Int64},
        {"signed long long", VoxelType::Int64},
        {"signed long long int", VoxelType::Int64},
        {"int64", VoxelType::Int64},
        {"int64_t", VoxelType::Int64},
        {"ulonglong", VoxelType::UInt64},
        {"unsigned long long", VoxelType::UInt64},
        {"unsigned long long int", VoxelType::UInt64},
        {"uint64", VoxelType::UInt64},
        {"uint64_t", VoxelType::UInt64},
        {"float", VoxelType::Float32},
        {"float32", VoxelType::Float32},
        {"double", VoxelType::Float64},
        {"float64", VoxelType::Float64},
    };
    const auto it = names.find(lower(name));
    if (it == names.end()) return std::nullopt;
    return it->second;
}

template <class T>
T loadSample(const unsigned char* p, bool swap) {
    using U = std::conditional_t<
        sizeof(T) == 1, std::uint8_t,
        std::conditional_t<sizeof(T) == 2, std::uint16_t,
                           std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    U u;
    std::memcpy(&u, p, sizeof(U));
    if (swap) {
        if constexpr (sizeof(U) == 2)
            u = __builtin_bswap16(u);
        else if constexpr (sizeof(U) == 4)
            u = __builtin_bswap32(u);
        else if constexpr (sizeof(U) == 8)
            u = __builtin_bswap64(u);
    }
    return std::bit_cast<T>(u);
}

template <class T>
void convert(const unsigned char* bytes, bool swap, std::size_t n, float* out) {
    // Blocks of samples in parallel: the conversion runs at memory speed beside zlib.
    constexpr std::size_t kBlock = 1 << 16;
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    parallelFor(blocks, [&](std::size_t b) {
        const std::size_t e = std::min(n, (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < e; ++i)
            out[i] = float(loadSample<T>(bytes + i * sizeof(T), swap));
    });
}

/// Binary samples in the file's byte order to float.
void convertSamples(const unsigned char* bytes, const SampleLayout& l, float* out) {
    const bool swap = l.bigEndian != (std::endian::native == std::endian::big);
    const std::size_t n = l.count();
    switch (l.type) {
    case VoxelType::Int8:
        return convert<std::int8_t>(bytes, false, n, out);
    case VoxelType::UInt8:
        return convert<std::uint8_t>(bytes, false, n, out);
    case VoxelType::Int16:
        return convert<std::int16_t>(bytes, swap, n, out);
    case VoxelType::UInt16:
        return convert<std::uint16_t>(bytes, swap, n, out);
    case VoxelType::Int32:
        return convert<std::int32_t>(bytes, swap, n, out);
    case VoxelType::UInt32:
        return convert<std::uint32_t>(bytes, swap, n, out);
    case VoxelType::Int64:
        return convert<std::int64_t>(bytes, swap, n, out);
    case VoxelType::UInt64:
        return convert<std::uint64_t>(bytes, swap, n, out);
    case VoxelType::Float32:
        return convert<float>(bytes, swap, n, out);
    case VoxelType::Float64:
        return convert<double>(bytes, swap, n, out);
    }
}

std::string describe(const SampleLayout& l) {
    return fmt::format("sizes {} {} {} of {}", l.size.x, l.size.y, l.size.z, voxelTypeName(l.type));
}

/// Inflates a gzip (or zlib) stream into exactly `out.size()` bytes.
void inflateExactly(const std::string& name, std::span<const unsigned char> in,
                    std::span<unsigned char> out, const SampleLayout& l) {
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw IoError(name, "zlib cannot start");
    struct End {
        z_stream& z;
        ~End() { inflateEnd(&z); }
    } end{z};
    std::size_t inPos = 0, outPos = 0;
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
        // zlib counts in uInt: feed and drain at most 1 GiB at a time.
        const std::size_t inChunk = std::min<std::size_t>(in.size() - inPos, 1u << 30);
        const std::size_t outChunk = std::min<std::size_t>(out.size() - outPos, 1u << 30);
        z.next_in = const_cast<unsigned char*>(in.data() + inPos);
        z.avail_in = uInt(inChunk);
        unsigned char spare;
        // With the output full, inflate into one spare byte: it either ends the stream
        // there (exactly the right size) or finds more data than the sizes say.
        z.next_out = outChunk ? out.data() + outPos : &spare;
        z.avail_out = outChunk ? uInt(outChunk) : 1;
        rc = inflate(&z, Z_NO_FLUSH);
        inPos += inChunk - z.avail_in;
        if (outChunk)
            outPos += outChunk - z.avail_out;
        else if (z.avail_out == 0)
            throw IoError(name, fmt::format("gzip data holds more than the {} bytes of {}",
                                            out.size(), describe(l)));
        if (rc == Z_STREAM_END) break;
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT)
            throw IoError(name, fmt::format("gzip data is corrupt after {} bytes ({})", outPos,
                                            z.msg ? z.msg : "zlib data error"));
        if (rc == Z_MEM_ERROR) throw IoError(name, "out of memory inflating the gzip data");
        if (rc == Z_BUF_ERROR && inPos == in.size())
            throw IoError(name, fmt::format("gzip stream cut short after {} of {} bytes ({})",
                                            outPos, out.size(), describe(l)));
    }
    if (outPos != out.size())
        throw IoError(name, fmt::format("gzip data holds {} bytes, {} need {}", outPos, describe(l),
                                        out.size()));
}

/// Inflates the gzip samples of `l` into floats: float32 in the host's byte order straight
/// into `out`, every other type a slice at a time through a small buffer converted as it
/// fills (no second copy of the whole volume: memory and page faults are what a reader
/// spends beside zlib).
void inflateSamples(const std::string& name, std::span<const unsigned char> in,
                    const SampleLayout& l, float* out, std::size_t skip) {
    const bool swap = l.bigEndian != (std::endian::native == std::endian::big);
    if (l.type == VoxelType::Float32 && !swap && skip == 0) {
        inflateExactly(name, in, {reinterpret_cast<unsigned char*>(out), l.bytes()}, l);
        return;
    }
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw IoError(name, "zlib cannot start");
    struct End {
        z_stream& z;
        ~End() { inflateEnd(&z); }
    } end{z};
    const std::size_t sampleBytes = voxelBytes(l.type);
    const std::size_t chunkSamples = (std::size_t(1) << 18);
    std::vector<unsigned char> chunk(chunkSamples * sampleBytes);
    std::size_t inPos = 0, done = 0; // samples converted
    const std::size_t total = l.count();
    int rc = Z_OK;
    SampleLayout part = l;
    // NRRD's byte skip counts bytes of the inflated stream (teem applies it after decoding):
    // inflate them into the chunk buffer and drop them.
    for (std::size_t dropped = 0; dropped < skip;) {
        const std::size_t want = std::min(skip - dropped, chunk.size());
        const std::size_t inChunk = std::min<std::size_t>(in.size() - inPos, 1u << 30);
        z.next_in = const_cast<unsigned char*>(in.data() + inPos);
        z.avail_in = uInt(inChunk);
        z.next_out = chunk.data();
        z.avail_out = uInt(want);
        rc = inflate(&z, Z_NO_FLUSH);
        inPos += inChunk - z.avail_in;
        dropped += want - z.avail_out;
        if (rc == Z_STREAM_END && dropped < skip)
            throw IoError(
                name, fmt::format("byte skip {} is past the gzip data's {} bytes", skip, dropped));
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR ||
            (rc == Z_BUF_ERROR && inPos == in.size()))
            throw IoError(name, fmt::format("gzip data is corrupt or cut short within its byte "
                                            "skip ({} of {} bytes)",
                                            dropped, skip));
    }
    while (true) {
        const std::size_t want = std::min(chunkSamples, total - done) * sampleBytes;
        std::size_t got = 0;
        while (got < want && rc != Z_STREAM_END) {
            const std::size_t inChunk = std::min<std::size_t>(in.size() - inPos, 1u << 30);
            z.next_in = const_cast<unsigned char*>(in.data() + inPos);
            z.avail_in = uInt(inChunk);
            z.next_out = chunk.data() + got;
            z.avail_out = uInt(want - got);
            rc = inflate(&z, Z_NO_FLUSH);
            inPos += inChunk - z.avail_in;
            got = want - z.avail_out;
            if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT)
                throw IoError(name, fmt::format("gzip data is corrupt after {} bytes ({})",
                                                done * sampleBytes + got,
                                                z.msg ? z.msg : "zlib data error"));
            if (rc == Z_MEM_ERROR) throw IoError(name, "out of memory inflating the gzip data");
            if (rc == Z_BUF_ERROR && inPos == in.size())
                throw IoError(name, fmt::format("gzip stream cut short after {} of {} bytes ({})",
                                                done * sampleBytes + got, l.bytes(), describe(l)));
        }
        if (got < want)
            throw IoError(name, fmt::format("gzip data holds {} bytes, {} need {}",
                                            done * sampleBytes + got, describe(l), l.bytes()));
        part.size = glm::ivec3(int(want / sampleBytes), 1, 1);
        convertSamples(chunk.data(), part, out + done);
        done += want / sampleBytes;
        if (done == total) break;
    }
    if (rc != Z_STREAM_END) {
        // All the samples are in: the stream must end here.
        unsigned char spare;
        z.next_in = const_cast<unsigned char*>(in.data() + inPos);
        z.avail_in = uInt(std::min<std::size_t>(in.size() - inPos, 1u << 30));
        z.next_out = &spare;
        z.avail_out = 1;
        rc = inflate(&z, Z_NO_FLUSH);
        if (z.avail_out == 0)
            throw IoError(name, fmt::format("gzip data holds more than the {} bytes of {}",
                                            l.bytes(), describe(l)));
        if (rc != Z_STREAM_END && rc != Z_OK && rc != Z_BUF_ERROR)
            throw IoError(name, fmt::format("gzip data is corrupt after {} bytes ({})", l.bytes(),
                                            z.msg ? z.msg : "zlib data error"));
        if (rc != Z_STREAM_END)
            throw IoError(name, fmt::format("gzip stream cut short after {} of {} bytes ({})",
                                            l.bytes(), l.bytes(), describe(l)));
    }
}

/// Text samples (NRRD's ascii encoding): numbers separated by white space (or commas).
void parseAscii(const std::string& name, std::string_view text, const SampleLayout& l, float* out) {
    const std::size_t n = l.count();
    std::size_t got = 0;
    const char* p = text.data();
    const char* e = p + text.size();
    auto separator = [](char c) { return std::isspace(static_cast<unsigned char>(c)) || c == ','; };
    while (true) {
        while (p < e && separator(*p)) ++p;
        if (p == e) break;
        double v;
        const auto r = std::from_chars(p, e, v);
        if (r.ec != std::errc() && !(r.ec == std::errc::result_out_of_range)) {
            // The offending word, up to white space (the message stays one line).
            const char* w = p;
            while (w < e && w - p < 12 && !separator(*w) &&
                   std::isprint(static_cast<unsigned char>(*w)))
                ++w;
            throw IoError(name, fmt::format("ascii sample {} is not a number (\"{}\")", got + 1,
                                            std::string(p, w)));
        }
        if (got == n)
            throw IoError(name, fmt::format("ascii data holds more than the {} samples of {}", n,
                                            describe(l)));
        out[got++] = float(v);
        p = r.ptr;
    }
    if (got != n)
        throw IoError(
            name, fmt::format("ascii data ends after {} of {} samples ({})", got, n, describe(l)));
}

/// Hex bytes (NRRD's hex encoding): two digits a byte, white space anywhere.
std::vector<unsigned char> parseHex(const std::string& name, std::string_view text,
                                    const SampleLayout& l) {
    std::vector<unsigned char> bytes;
    bytes.reserve(l.bytes());
    int nibbles = 0;
    unsigned value = 0;
    for (const char c : text) {
        if (std::isspace(static_cast<unsigned char>(c))) continue;
        const int d = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                      : (c >= 'a' && c <= 'f')                    ? c - 'a' + 10
                      : (c >= 'A' && c <= 'F')                    ? c - 'A' + 10
                                                                  : -1;
        if (d < 0)
            throw IoError(name, fmt::format("hex data holds byte 0x{:02x}, not a hex digit",
                                            static_cast<unsigned char>(c)));
        value = value * 16 + unsigned(d);
        if (++nibbles == 2) {
            if (bytes.size() == l.bytes())
                throw IoError(name, fmt::format("hex data holds more than the {} bytes of {}",
                                                l.bytes(), describe(l)));
            bytes.push_back((unsigned char)value);
            nibbles = 0;
            value = 0;
        }
    }
    if (nibbles) throw IoError(name, "hex data ends in half a byte");
    if (bytes.size() != l.bytes())
        throw IoError(name, fmt::format("hex data ends after {} of {} bytes ({})", bytes.size(),
                                        l.bytes(), describe(l)));
    return bytes;
}

/// The samples of `l` from `data` (the whole data file, or what follows an attached
/// header), after the byte and line skips.
VolumeSamples decodeSamples(const std::string& name, std::span<const unsigned char> data,
                            const SampleLayout& l) {
    std::size_t start = 0;
    for (long long line = 0; line < l.lineSkip; ++line) {
        const auto* nl = static_cast<const unsigned char*>(
            std::memchr(data.data() + start, '\n', data.size() - start));
        if (!nl)
            throw IoError(
                name, fmt::format("line skip {}: the data has only {} lines", l.lineSkip, line));
        start = std::size_t(nl - data.data()) + 1;
    }
    if (l.byteSkip == -1) {
        if (l.encoding != Encoding::Raw)
            throw IoError(name, "byte skip -1 (data at the end) is only for raw encoding");
        if (data.size() - start < l.bytes())
            throw IoError(name, fmt::format("data is {} bytes, {} need {}", data.size() - start,
                                            describe(l), l.bytes()));
        start = data.size() - l.bytes();
    } else if (l.encoding != Encoding::Gzip) { // gzip: the skip is in the inflated stream
        if (std::uint64_t(l.byteSkip) > data.size() - start)
            throw IoError(name, fmt::format("byte skip {} is past the data's {} bytes", l.byteSkip,
                                            data.size() - start));
        start += std::size_t(l.byteSkip);
    }
    const auto payload = data.subspan(start);
    VolumeSamples values(l.count());
    switch (l.encoding) {
    case Encoding::Raw:
        if (payload.size() != l.bytes())
            throw IoError(name, fmt::format("data is {} bytes, {} need {}", payload.size(),
                                            describe(l), l.bytes()));
        convertSamples(payload.data(), l, values.data());
        break;
    case Encoding::Gzip:
        inflateSamples(name, payload, l, values.data(), std::size_t(std::max(0LL, l.byteSkip)));
        break;
    case Encoding::Ascii:
        parseAscii(name,
                   std::string_view(reinterpret_cast<const char*>(payload.data()), payload.size()),
                   l, values.data());
        break;
    case Encoding::Hex: {
        const auto bytes = parseHex(
            name, std::string_view(reinterpret_cast<const char*>(payload.data()), payload.size()),
            l);
        convertSamples(bytes.data(), l, values.data());
        break;
    }
    }
    return values;
}

/// The most a data file can hold for `l`: raw bytes (plus skips), or any compressed or
/// text size (bounded by what a text encoding can spend a sample).
std::uint64_t maxDataBytes(const SampleLayout& l) {
    return std::uint64_t(l.bytes()) * 64 + (1u << 20) + std::uint64_t(std::max(0LL, l.byteSkip));
}

/// A file mapped read-only: the reader inflates or converts straight from the page cache,
/// with no copy of a file that can be gigabytes (and no page faults on a fresh buffer).
class MappedFile {
  public:
    MappedFile(const fs::path& path, std::uint64_t maxBytes) {
        const std::uint64_t size = checkInputFile(path);
        if (size > maxBytes)
            throw IoError(path.string(), fmt::format("is {} bytes, past the {} its header allows",
                                                     size, maxBytes));
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw IoError(path.string(), std::strerror(errno));
        void* p = ::mmap(nullptr, std::size_t(size), PROT_READ, MAP_PRIVATE, fd, 0);
        const int err = errno;
        ::close(fd);
        if (p == MAP_FAILED) throw IoError(path.string(), std::strerror(err));
        ::madvise(p, std::size_t(size), MADV_SEQUENTIAL);
        m_data = static_cast<const unsigned char*>(p);
        m_size = std::size_t(size);
    }
    ~MappedFile() { ::munmap(const_cast<unsigned char*>(m_data), m_size); }
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    std::span<const unsigned char> bytes() const { return {m_data, m_size}; }

  private:
    const unsigned char* m_data = nullptr;
    std::size_t m_size = 0;
};

void checkSizes(const std::string& name, const glm::ivec3& s) {
    if (std::uint64_t(s.x) * std::uint64_t(s.y) * std::uint64_t(s.z) > kMaxVoxels)
        throw IoError(name, fmt::format("sizes {} {} {} are past the {} samples chiaro reads", s.x,
                                        s.y, s.z, kMaxVoxels));
}

// ---- NRRD ----------------------------------------------------------------------------

long long parseInteger(const std::string& name, const std::string& field, const std::string& text) {
    long long v = 0;
    const std::string t = trim(text);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
        throw IoError(name, fmt::format("{}: \"{}\" is not an integer", field, t));
    return v;
}

double parseReal(const std::string& name, const std::string& field, const std::string& text) {
    const std::string t = lower(trim(text));
    if (t == "nan") return std::nan("");
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
        throw IoError(name, fmt::format("{}: \"{}\" is not a number", field, t));
    return v;
}

std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        std::size_t j = i;
        while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j > i) out.push_back(s.substr(i, j - i));
        i = j;
    }
    return out;
}

/// "(1,0,0)" → the vector; "none" → nullopt. The count of components must be 3.
std::optional<glm::dvec3> parseVector(const std::string& name, const std::string& field,
                                      const std::string& text) {
    const std::string t = trim(text);
    if (lower(t) == "none") return std::nullopt;
    if (t.size() < 2 || t.front() != '(' || t.back() != ')')
        throw IoError(name, fmt::format("{}: \"{}\" is not a vector like (1,0,0)", field, t));
    std::vector<double> parts;
    std::size_t b = 1;
    while (b < t.size()) {
        std::size_t e = t.find(',', b);
        if (e == std::string::npos) e = t.size() - 1;
        parts.push_back(parseReal(name, field, t.substr(b, e - b)));
        b = e + 1;
    }
    if (parts.size() != 3)
        throw IoError(name, fmt::format("{}: \"{}\" has {} components; chiaro reads 3-D spaces",
                                        field, t, parts.size()));
    for (const double p : parts)
        if (!std::isfinite(p))
            throw IoError(name, fmt::format("{}: \"{}\" is not finite", field, t));
    return glm::dvec3(parts[0], parts[1], parts[2]);
}

/// The vectors of "space directions": groups in parentheses or "none", separated by
/// white space.
std::vector<std::optional<glm::dvec3>> parseDirections(const std::string& name,
                                                       const std::string& text) {
    std::vector<std::optional<glm::dvec3>> out;
    std::size_t i = 0;
    while (i < text.size()) {
        if (std::isspace(static_cast<unsigned char>(text[i]))) {
            ++i;
            continue;
        }
        std::size_t e;
        if (text[i] == '(') {
            e = text.find(')', i);
            if (e == std::string::npos)
                throw IoError(name, "space directions: a vector without its ')'");
            ++e;
        } else {
            e = i;
            while (e < text.size() && !std::isspace(static_cast<unsigned char>(text[e]))) ++e;
        }
        out.push_back(parseVector(name, "space directions", text.substr(i, e - i)));
        i = e;
    }
    return out;
}

Encoding encodingFromName(const std::string& name, const std::string& value) {
    const std::string v = lower(trim(value));
    if (v == "raw") return Encoding::Raw;
    if (v == "gz" || v == "gzip") return Encoding::Gzip;
    if (v == "txt" || v == "text" || v == "ascii") return Encoding::Ascii;
    if (v == "hex") return Encoding::Hex;
    if (v == "bz2" || v == "bzip2")
        throw IoError(name, "encoding bzip2 is not read (convert it: unu save -e gzip -f nrrd "
                            "-i IN -o OUT.nrrd)");
    throw IoError(name, fmt::format("encoding \"{}\" is unknown (raw, gzip, ascii, hex)", v));
}

/// The header's fields, checked once each; `dataOffset` is where attached data begins.
struct NrrdHeader {
    std::map<std::string, std::string> fields;
    std::size_t dataOffset = 0;
    bool blankLineFound = false;
};

NrrdHeader parseNrrdHeader(const std::string& name, std::span<const unsigned char> file) {
    const std::string_view text(reinterpret_cast<const char*>(file.data()), file.size());
    if (text.size() < 8 || text.substr(0, 7) != "NRRD000" ||
        !std::isdigit(static_cast<unsigned char>(text[7])))
        throw IoError(name, "not an NRRD file (no NRRD000X magic)");
    NrrdHeader h;
    std::size_t pos = text.find('\n');
    if (pos == std::string_view::npos) throw IoError(name, "header ends after its magic line");
    ++pos;
    int lineNo = 1;
    while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        const bool last = nl == std::string_view::npos;
        if (last) nl = text.size();
        std::string line(text.substr(pos, nl - pos));
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        pos = last ? nl : nl + 1;
        if (line.empty()) {
            h.blankLineFound = true;
            break;
        }
        if (line[0] == '#') continue;
        if (line.find(":=") != std::string::npos) continue; // a key/value pair
        const auto colon = line.find(": ");
        if (colon == std::string::npos)
            throw IoError(name, fmt::format("header line {} is not \"field: value\": \"{}\"",
                                            lineNo, line.substr(0, 60)));
        std::string field = lower(trim(line.substr(0, colon)));
        if (field == "datafile") field = "data file";
        if (field == "centerings") field = "centers";
        if (field == "byteskip") field = "byte skip";
        if (field == "lineskip") field = "line skip";
        if (!h.fields.emplace(field, trim(line.substr(colon + 2))).second)
            throw IoError(name, fmt::format("field \"{}\" is given twice", field));
    }
    h.dataOffset = pos;
    return h;
}

Volume volumeFromNrrd(const fs::path& path, std::span<const unsigned char> file) {
    const std::string name = path.string();
    const NrrdHeader h = parseNrrdHeader(name, file);
    auto field = [&](const std::string& f) -> const std::string* {
        const auto it = h.fields.find(f);
        return it == h.fields.end() ? nullptr : &it->second;
    };
    auto required = [&](const std::string& f) -> const std::string& {
        const std::string* v = field(f);
        if (!v) throw IoError(name, fmt::format("the required field \"{}\" is missing", f));
        return *v;
    };
    SampleLayout l;
    const std::string& typeName = required("type");
    const auto type = typeFromName(typeName);
    if (!type)
        throw IoError(
            name, fmt::format("type \"{}\" is unknown (int8 … uint64, float, double)", typeName));
    l.type = *type;
    const long long dimension = parseInteger(name, "dimension", required("dimension"));
    const auto sizeWords = words(required("sizes"));
    if (dimension < 1 || dimension > 16)
        throw IoError(name, fmt::format("dimension {} is not within 1..16", dimension));
    if (std::ssize(sizeWords) != dimension)
        throw IoError(name, fmt::format("sizes gives {} numbers for dimension {}", sizeWords.size(),
                                        dimension));
    std::vector<long long> sizes;
    for (const auto& w : sizeWords) {
        const long long s = parseInteger(name, "sizes", w);
        if (s < 1 || s > (1 << 24))
            throw IoError(name, fmt::format("sizes: {} is not a size within 1..16777216", s));
        sizes.push_back(s);
    }
    // A leading axis of one sample (a 4-D file of scalars) is a 3-D volume.
    int firstSpatial = 0;
    if (dimension == 4 && sizes[0] == 1)
        firstSpatial = 1;
    else if (dimension != 3)
        throw IoError(name, fmt::format("dimension {} (sizes {}): chiaro reads 3-D scalar volumes",
                                        dimension, required("sizes")));
    l.size = glm::ivec3(int(sizes[firstSpatial]), int(sizes[firstSpatial + 1]),
                        int(sizes[firstSpatial + 2]));
    checkSizes(name, l.size);
    l.encoding = encodingFromName(name, required("encoding"));
    if (voxelBytes(l.type) > 1 && (l.encoding == Encoding::Raw || l.encoding == Encoding::Gzip ||
                                   l.encoding == Encoding::Hex)) {
        const std::string e = lower(required("endian"));
        if (e == "little")
            l.bigEndian = false;
        else if (e == "big")
            l.bigEndian = true;
        else
            throw IoError(name, fmt::format("endian \"{}\" is neither little nor big", e));
    }
    if (const auto* s = field("byte skip")) {
        l.byteSkip = parseInteger(name, "byte skip", *s);
        if (l.byteSkip < -1)
            throw IoError(name, fmt::format("byte skip {} is below -1", l.byteSkip));
    }
    if (const auto* s = field("line skip")) {
        l.lineSkip = parseInteger(name, "line skip", *s);
        if (l.lineSkip < 0)
            throw IoError(name, fmt::format("line skip {} is negative", l.lineSkip));
    }

    Volume v;
    v.size = l.size;
    v.storedType = l.type;
    if (const auto* s = field("space")) v.space = lower(*s);
    if (const auto* s = field("space dimension")) {
        if (parseInteger(name, "space dimension", *s) != 3)
            throw IoError(name, fmt::format("space dimension {}: chiaro reads 3-D spaces", *s));
    }
    if (const auto* s = field("space directions")) {
        const auto dirs = parseDirections(name, *s);
        if (std::ssize(dirs) != dimension)
            throw IoError(name, fmt::format("space directions gives {} vectors for dimension {}",
                                            dirs.size(), dimension));
        for (int a = 0; a < 3; ++a) {
            const auto& d = dirs[std::size_t(firstSpatial + a)];
            if (!d)
                throw IoError(name,
                              fmt::format("space directions: spatial axis {} is \"none\"", a));
            v.toWorld.axes[a] = *d;
        }
        if (firstSpatial && dirs[0])
            throw IoError(name, "space directions: the axis of one sample must be \"none\"");
        if (std::abs(glm::determinant(v.toWorld.axes)) < 1e-30)
            throw IoError(name, "space directions are degenerate (the axes span no volume)");
    } else if (const auto* s = field("spacings")) {
        const auto w = words(*s);
        if (std::ssize(w) != dimension)
            throw IoError(name, fmt::format("spacings gives {} numbers for dimension {}", w.size(),
                                            dimension));
        for (int a = 0; a < 3; ++a) {
            const double sp = parseReal(name, "spacings", w[std::size_t(firstSpatial + a)]);
            if (!(std::isfinite(sp) && sp != 0))
                throw IoError(name, fmt::format("spacings: {} is not a finite, non-zero spacing",
                                                w[std::size_t(firstSpatial + a)]));
            v.toWorld.axes[a] = glm::dvec3(0.0);
            v.toWorld.axes[a][a] = sp;
        }
    }
    if (const auto* s = field("space origin")) {
        const auto o = parseVector(name, "space origin", *s);
        if (!o) throw IoError(name, "space origin is \"none\"");
        v.toWorld.origin = *o;
    }
    if (const auto* s = field("space units")) {
        // Three quoted strings; chiaro keeps the first ("mm" for every medical file).
        const auto q = s->find('"');
        const auto q2 = q == std::string::npos ? q : s->find('"', q + 1);
        if (q2 != std::string::npos) v.units = s->substr(q + 1, q2 - q - 1);
    }

    if (const auto* df = field("data file")) {
        const auto w = words(*df);
        if (w.empty()) throw IoError(name, "data file is empty");
        if (w.size() > 1 || lower(w[0]) == "list")
            throw IoError(name, fmt::format("data file \"{}\": chiaro reads one data file, not a "
                                            "list or a numbered series",
                                            *df));
        fs::path data = w[0];
        if (data.is_relative()) data = path.parent_path() / data;
        const MappedFile bytes(data, maxDataBytes(l));
        v.values = decodeSamples(data.string(), bytes.bytes(), l);
    } else {
        if (!h.blankLineFound)
            throw IoError(name, "header ends without the blank line before its data (or a "
                                "\"data file\" field)");
        v.values = decodeSamples(name, file.subspan(h.dataOffset), l);
    }
    return v;
}

// ---- raw with a JSON sidecar -------------------------------------------------------------

std::string extensionLower(const fs::path& p) {
    return lower(p.extension().string());
}

Volume volumeFromSidecar(const fs::path& sidecar, std::optional<fs::path> dataPath) {
    const std::string name = sidecar.string();
    const auto text = readInputFile(sidecar, kMaxHeaderBytes);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::exception& e) {
        throw IoError(name, "is not JSON: " + jsonProblem(e));
    }
    if (!j.is_object()) throw IoError(name, "is not a JSON object");
    auto need = [&](const char* key) -> const nlohmann::json& {
        if (!j.contains(key))
            throw IoError(name, fmt::format("the sidecar's \"{}\" is missing", key));
        return j[key];
    };
    auto numbers = [&](const char* key, std::size_t n) {
        const auto& a = need(key);
        if (!a.is_array() || a.size() != n)
            throw IoError(name, fmt::format("\"{}\" must be an array of {} numbers", key, n));
        std::vector<double> out;
        for (const auto& x : a) {
            if (!x.is_number())
                throw IoError(name, fmt::format("\"{}\" must be an array of {} numbers", key, n));
            out.push_back(x.get<double>());
            if (!std::isfinite(out.back()))
                throw IoError(name, fmt::format("\"{}\" holds a non-finite number", key));
        }
        return out;
    };
    SampleLayout l;
    const auto sizes = numbers("sizes", 3);
    for (int a = 0; a < 3; ++a) {
        if (sizes[a] < 1 || sizes[a] > (1 << 24) || sizes[a] != std::floor(sizes[a]))
            throw IoError(name,
                          fmt::format("sizes: {} is not a size within 1..16777216", sizes[a]));
        l.size[a] = int(sizes[a]);
    }
    checkSizes(name, l.size);
    const auto& type = need("type");
    const auto t = type.is_string() ? typeFromName(type.get<std::string>()) : std::nullopt;
    if (!t) throw IoError(name, "\"type\" must name a sample type (int8 … uint64, float, double)");
    l.type = *t;
    if (j.contains("encoding")) {
        const auto& e = j["encoding"];
        const std::string s = e.is_string() ? lower(e.get<std::string>()) : "";
        if (s == "raw")
            l.encoding = Encoding::Raw;
        else if (s == "gzip" || s == "gz")
            l.encoding = Encoding::Gzip;
        else
            throw IoError(name, "\"encoding\" must be \"raw\" or \"gzip\"");
    }
    if (voxelBytes(l.type) > 1) {
        const auto& e = need("endian");
        const std::string s = e.is_string() ? lower(e.get<std::string>()) : "";
        if (s != "little" && s != "big")
            throw IoError(name, "\"endian\" must be \"little\" or \"big\"");
        l.bigEndian = s == "big";
    }
    if (j.contains("byte skip")) {
        if (!j["byte skip"].is_number_integer() || j["byte skip"].get<long long>() < -1)
            throw IoError(name, "\"byte skip\" must be an integer of -1 or more");
        l.byteSkip = j["byte skip"].get<long long>();
    }
    Volume v;
    v.size = l.size;
    v.storedType = l.type;
    if (j.contains("space directions")) {
        const auto& d = j["space directions"];
        if (!d.is_array() || d.size() != 3)
            throw IoError(name, "\"space directions\" must be three vectors of three numbers");
        for (int a = 0; a < 3; ++a) {
            if (!d[a].is_array() || d[a].size() != 3)
                throw IoError(name, "\"space directions\" must be three vectors of three numbers");
            for (int c = 0; c < 3; ++c) {
                if (!d[a][c].is_number() || !std::isfinite(d[a][c].get<double>()))
                    throw IoError(name, "\"space directions\" must be three vectors of three "
                                        "finite numbers");
                v.toWorld.axes[a][c] = d[a][c].get<double>();
            }
        }
        if (std::abs(glm::determinant(v.toWorld.axes)) < 1e-30)
            throw IoError(name, "\"space directions\" are degenerate (the axes span no volume)");
    } else if (j.contains("spacing")) {
        const auto s = numbers("spacing", 3);
        for (int a = 0; a < 3; ++a) {
            if (s[a] == 0) throw IoError(name, "\"spacing\" must be non-zero");
            v.toWorld.axes[a] = glm::dvec3(0.0);
            v.toWorld.axes[a][a] = s[a];
        }
    }
    if (j.contains("origin")) {
        const auto o = numbers("origin", 3);
        v.toWorld.origin = glm::dvec3(o[0], o[1], o[2]);
    }
    if (j.contains("units")) {
        if (!j["units"].is_string()) throw IoError(name, "\"units\" must be a string");
        v.units = j["units"].get<std::string>();
    }
    if (j.contains("data file")) {
        if (!j["data file"].is_string()) throw IoError(name, "\"data file\" must be a string");
        fs::path d = j["data file"].get<std::string>();
        dataPath = d.is_relative() ? sidecar.parent_path() / d : d;
    }
    if (!dataPath) {
        const std::string s = sidecar.string();
        dataPath = fs::path(s.substr(0, s.size() - 5));
        if (extensionLower(*dataPath).empty())
            dataPath = fs::path(s.substr(0, s.size() - 5) + ".raw");
    }
    const MappedFile bytes(*dataPath, maxDataBytes(l));
    v.values = decodeSamples(dataPath->string(), bytes.bytes(), l);
    return v;
}

} // namespace

Volume readNrrd(const fs::path& path) {
    checkInputFile(path);
    // An attached file is read whole (its data follows the header); a detached header is
    // small. The limit only guards against a device or a huge non-NRRD file.
    const MappedFile file(path, kMaxVoxels * 8 * 8);
    return volumeFromNrrd(path, file.bytes());
}

Volume readRawVolume(const fs::path& path) {
    if (extensionLower(path) == ".json") return volumeFromSidecar(path, std::nullopt);
    const fs::path besides[] = {fs::path(path.string() + ".json"),
                                fs::path(path).replace_extension(".json")};
    for (const auto& s : besides)
        if (fs::is_regular_file(s)) return volumeFromSidecar(s, path);
    checkInputFile(path);
    throw IoError(path.string(),
                  fmt::format("raw samples need a JSON sidecar ({} or {}) giving "
                              "their sizes and type",
                              besides[0].filename().string(), besides[1].filename().string()));
}

Volume readVolume(const fs::path& path, const VolumeReadOptions& options) {
    const auto noGrid = [&] {
        if (!options.grid.empty())
            throw IoError(path.string(), fmt::format("is not an OpenVDB file, so it has no "
                                                     "grid '{}' to choose",
                                                     options.grid));
    };
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        noGrid();
        return readDicom(path); // a series of slices
    }
    checkInputFile(path);
    if (isVdbFile(path)) return readVdb(path, options.grid, options.vdbGrids);
    noGrid();
    if (isDicomFile(path)) return readDicom(path);
    const std::string ext = extensionLower(path);
    if (ext == ".json") return readRawVolume(path);
    // By content: the NRRD magic, whatever the extension.
    unsigned char magic[8] = {};
    if (FILE* f = std::fopen(path.c_str(), "rb")) {
        const std::size_t n = std::fread(magic, 1, sizeof magic, f);
        std::fclose(f);
        if (n >= 7 && std::memcmp(magic, "NRRD000", 7) == 0) return readNrrd(path);
    }
    if (ext == ".nrrd" || ext == ".nhdr") return readNrrd(path); // names the missing magic
    if (ext == ".raw" || ext == ".vol" || ext == ".bin" || ext == ".dat")
        return readRawVolume(path);
    throw IoError(path.string(), "is not a volume chiaro reads (NRRD .nrrd/.nhdr, raw samples "
                                 "with a .json sidecar, a DICOM file or a folder of slices, "
                                 "an OpenVDB .vdb file)");
}

void writeNrrd(const fs::path& path, const Volume& v, bool gzip) {
    // Integer samples of 8 or 16 bits are written as such (a CT's int16), others as float.
    VoxelType type = VoxelType::Float32;
    switch (v.storedType) {
    case VoxelType::Int8:
    case VoxelType::UInt8:
    case VoxelType::Int16:
    case VoxelType::UInt16:
        type = v.storedType;
        break;
    default:
        break;
    }
    std::string header =
        fmt::format("NRRD0004\n# written by chiaro\ntype: {}\ndimension: 3\n", voxelTypeName(type));
    header += fmt::format("sizes: {} {} {}\nencoding: {}\n", v.size.x, v.size.y, v.size.z,
                          gzip ? "gzip" : "raw");
    if (voxelBytes(type) > 1) header += "endian: little\n";
    if (!v.space.empty())
        header += fmt::format("space: {}\n", v.space);
    else
        header += "space dimension: 3\n";
    const auto& a = v.toWorld.axes;
    header += fmt::format("space directions: ({:.17g},{:.17g},{:.17g}) ({:.17g},{:.17g},{:.17g}) "
                          "({:.17g},{:.17g},{:.17g})\n",
                          a[0].x, a[0].y, a[0].z, a[1].x, a[1].y, a[1].z, a[2].x, a[2].y, a[2].z);
    const auto& o = v.toWorld.origin;
    header += fmt::format("space origin: ({:.17g},{:.17g},{:.17g})\n", o.x, o.y, o.z);
    if (!v.units.empty()) header += fmt::format("space units: \"{0}\" \"{0}\" \"{0}\"\n", v.units);
    header += "\n";
    static_assert(std::endian::native == std::endian::little, "writeNrrd writes host samples");
    std::vector<unsigned char> narrow;
    const auto* raw = reinterpret_cast<const unsigned char*>(v.values.data());
    std::size_t rawBytes = v.values.size() * sizeof(float);
    const auto pack = [&]<class T>(T) {
        narrow.resize(v.values.size() * sizeof(T));
        for (std::size_t i = 0; i < v.values.size(); ++i) {
            const float x =
                std::clamp(std::round(v.values[i]), float(std::numeric_limits<T>::lowest()),
                           float(std::numeric_limits<T>::max()));
            const T t = std::isfinite(x) ? T(x) : T(0);
            std::memcpy(narrow.data() + i * sizeof(T), &t, sizeof(T));
        }
        raw = narrow.data();
        rawBytes = narrow.size();
    };
    if (type == VoxelType::Int8) pack(std::int8_t{});
    if (type == VoxelType::UInt8) pack(std::uint8_t{});
    if (type == VoxelType::Int16) pack(std::int16_t{});
    if (type == VoxelType::UInt16) pack(std::uint16_t{});
    std::vector<unsigned char> compressed;
    if (gzip) {
        z_stream z{};
        // 15 + 16: a gzip wrapper (NRRD's gzip encoding). Level 1: noisy float samples
        // compress little better at zlib's default 6, at a third of the speed.
        if (deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
            throw IoError(path.string(), "zlib cannot start");
        struct End {
            z_stream& z;
            ~End() { deflateEnd(&z); }
        } end{z};
        std::size_t inPos = 0;
        int rc = Z_OK;
        std::vector<unsigned char> chunk(1 << 20);
        while (rc != Z_STREAM_END) { // zlib counts in uInt: 1 GiB of input at a time
            const std::size_t in = std::min<std::size_t>(rawBytes - inPos, 1u << 30);
            z.next_in = const_cast<unsigned char*>(raw + inPos);
            z.avail_in = uInt(in);
            const bool last = inPos + in == rawBytes;
            do {
                z.next_out = chunk.data();
                z.avail_out = uInt(chunk.size());
                rc = deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
                if (rc == Z_STREAM_ERROR)
                    throw IoError(path.string(), "zlib could not compress the samples");
                compressed.insert(compressed.end(), chunk.data(),
                                  chunk.data() + (chunk.size() - z.avail_out));
            } while (z.avail_out == 0);
            inPos += in - z.avail_in;
        }
    }
    const std::span<const unsigned char> pieces[] = {
        {reinterpret_cast<const unsigned char*>(header.data()), header.size()},
        gzip ? std::span<const unsigned char>(compressed)
             : std::span<const unsigned char>(raw, rawBytes)};
    AtomicFile file(path);
    writeFileChecked(file.tempPath(), pieces, path.string());
    file.commit();
}

} // namespace chiaro
