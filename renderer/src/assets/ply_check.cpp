#include "ply_check.h"

#include <charconv>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string_view>
#include <vector>

#include "mesh_loading.h"
#include "stone/model/error.h"

namespace stone {

namespace {

struct PlyType {
    const char* name;
    int bytes;
    bool isFloat;
    bool isSigned;
};

constexpr PlyType kTypes[] = {
    {"char", 1, false, true},    {"uchar", 1, false, false},  {"short", 2, false, true},
    {"ushort", 2, false, false}, {"int", 4, false, true},     {"uint", 4, false, false},
    {"float", 4, true, true},    {"double", 8, true, true},   {"int8", 1, false, true},
    {"uint8", 1, false, false},  {"int16", 2, false, true},   {"uint16", 2, false, false},
    {"int32", 4, false, true},   {"uint32", 4, false, false}, {"float32", 4, true, true},
    {"float64", 8, true, true},
};

const PlyType* find_type(const std::string& name) {
    for (const PlyType& t : kTypes)
        if (name == t.name) return &t;
    return nullptr;
}

struct Property {
    const PlyType* value = nullptr;
    const PlyType* count = nullptr;  // null for a scalar property
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Header {
    Format format = Format::Ascii;
    std::vector<Element> elements;
    std::size_t bodyOffset = 0;
    int bodyLine = 1;  // the line the body starts on
};

// The PLY grammar, one line at a time:
//   ply / format ascii|binary_little_endian|binary_big_endian 1.0 / comment ... / obj_info ... /
//   element NAME COUNT / property TYPE NAME / property list TYPE TYPE NAME / end_header
// Any other line is free text (Blender 2.4 writes one without "comment"), but OpenMesh reads the
// header word by word, not line by line, so a keyword inside such a line would act: refused.
void parse_line(const std::string& line, int number, Header& h, const std::string& path) {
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
    // OpenMesh loops forever without a format line: it must come second.
    if (number == 2 && (w.empty() || w[0] != "format")) fail("expected the format line second");
    if (w.empty()) fail("empty line");
    const std::string& k = w[0];
    if (k == "comment" || k == "obj_info") return;
    if (k == "format") {
        if (number != 2) fail("a second format line");
        if (w.size() != 3 || w[2] != "1.0") fail("expected 'format FORMAT 1.0'");
        if (w[1] == "ascii")
            h.format = Format::Ascii;
        else if (w[1] == "binary_little_endian")
            h.format = Format::BinaryLittle;
        else if (w[1] == "binary_big_endian")
            h.format = Format::BinaryBig;
        else
            fail("unknown format '" + w[1] + "'");
    } else if (k == "element") {
        Element e;
        if (w.size() == 3) {
            e.name = w[1];
            const auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            if (ec != std::errc() || end != w[2].data() + w[2].size())
                fail("element count '" + w[2] + "' is not a whole number");
        } else {
            fail("expected 'element NAME COUNT'");
        }
        h.elements.push_back(e);
    } else if (k == "property") {
        if (h.elements.empty()) fail("a property before any element");
        Property p;
        if (w.size() == 5 && w[1] == "list") {
            p.count = find_type(w[2]);
            p.value = find_type(w[3]);
            if (p.count && p.count->isFloat) fail("a list count of floating type '" + w[2] + "'");
        } else if (w.size() == 3) {
            p.value = find_type(w[1]);
        }
        if (!p.value || (w[1] == "list" && !p.count))
            fail(
                "expected 'property TYPE NAME' or 'property list TYPE TYPE NAME' with known "
                "types");
        h.elements.back().properties.push_back(p);
    } else if (k == "end_header") {
        if (w.size() != 1) fail("expected 'end_header' alone");
    } else {
        for (const std::string& word : w)
            if (word == "element" || word == "property" || word == "end_header" || word == "format")
                fail("'" + word + "' inside a line that starts with '" + k + "'");
    }
}

Header parse_header(const std::string& data, const std::string& path) {
    Header h;
    const std::size_t limit = std::min<std::size_t>(data.size(), 65536);
    std::size_t pos = 0;
    for (int number = 1; pos < limit; ++number) {
        std::size_t end = data.find('\n', pos);
        if (end == std::string::npos) end = data.size();
        std::string line = data.substr(pos, end - pos);
        pos = end + 1;
        parse_line(line, number, h, path);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        // Exactly "end_header": OpenMesh reads on forever past "end_headerXYZ".
        if (line == "end_header") {
            h.bodyOffset = std::min(pos, data.size());
            h.bodyLine = number + 1;
            for (const Element& e : h.elements)
                // A row of nothing: OpenMesh would loop `count` times reading no bytes.
                if (e.count > 0 && e.properties.empty())
                    throw Error(path + ": PLY element '" + e.name + "' has rows but no properties");
            return h;
        }
    }
    throw Error(path + ": PLY header has no end_header line");
}

// The body, walked against the header. `fail` names the element and row.
class BodyWalker {
  public:
    BodyWalker(const std::string& data, const Header& h, const std::string& path)
        : data_(data), h_(h), path_(path), pos_(h.bodyOffset), line_(h.bodyLine) {}

    void walk() {
        for (const Element& e : h_.elements) {
            element_ = &e;
            for (row_ = 0; row_ < e.count; ++row_)
                for (const Property& p : e.properties) {
                    if (!p.count) {
                        value(*p.value);
                        continue;
                    }
                    const double n = value(*p.count);
                    if (n < 0) fail("a negative list count");
                    for (std::uint64_t i = 0; i < std::uint64_t(n); ++i) value(*p.value);
                }
        }
    }

  private:
    [[noreturn]] void fail(const std::string& why) const {
        std::string where =
            path_ + ": PLY element '" + element_->name + "' row " + std::to_string(row_);
        if (h_.format == Format::Ascii) where += " (line " + std::to_string(line_) + ")";
        throw Error(where + ": " + why);
    }

    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "'" + std::string(...).
    [[noreturn]] void not_a(std::string_view token, const char* what) const {
        std::string why = "'";
        why.append(token);
        why += "' is not a ";
        why += what;
        fail(why);
    }

    // Reads one value of type `t`; returns it (as a double: exact for every count that matters).
    double value(const PlyType& t) {
        return h_.format == Format::Ascii ? ascii_value(t) : binary_value(t);
    }

    double ascii_value(const PlyType& t) {
        while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
            line_ += data_[pos_] == '\n';
            ++pos_;
        }
        if (pos_ >= data_.size()) fail("the file ends early (truncated)");
        const std::size_t start = pos_;
        while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_])))
            ++pos_;
        std::string_view token(data_.data() + start, pos_ - start);
        const std::string_view original = token;
        if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
        const char* first = token.data();
        const char* last = first + token.size();
        if (t.isFloat) {
            double v = 0.0;
            const auto [end, ec] = std::from_chars(first, last, v);
            if (ec != std::errc() || end != last) not_a(original, "number");
            return v;
        }
        long long v = 0;
        const auto [end, ec] = std::from_chars(first, last, v);
        if (ec != std::errc() || end != last || !fits(t, v)) not_a(original, t.name);
        return double(v);
    }

    static bool fits(const PlyType& t, long long v) {
        const int bits = 8 * t.bytes;
        if (t.isSigned) return v >= -(1LL << (bits - 1)) && v < (1LL << (bits - 1));
        return v >= 0 && v < (1LL << bits);
    }

    double binary_value(const PlyType& t) {
        if (data_.size() - pos_ < std::size_t(t.bytes)) fail("the file ends early (truncated)");
        std::uint64_t bits = 0;
        for (int i = 0; i < t.bytes; ++i) {
            const int shift = h_.format == Format::BinaryLittle ? 8 * i : 8 * (t.bytes - 1 - i);
            bits |= std::uint64_t(static_cast<unsigned char>(data_[pos_ + i])) << shift;
        }
        pos_ += t.bytes;
        if (t.isFloat) return 0.0;  // any bit pattern is a float; later checks catch non-finite
        if (t.isSigned && t.bytes < 8 && (bits >> (8 * t.bytes - 1)))
            return double(std::int64_t(bits) - (std::int64_t(1) << (8 * t.bytes)));
        return double(bits);
    }

    const std::string& data_;
    const Header& h_;
    const std::string& path_;
    std::size_t pos_;
    int line_;
    const Element* element_ = nullptr;
    std::uint64_t row_ = 0;
};

}  // namespace

PlyCounts check_ply(const std::string& data, const std::string& path) {
    const Header h = parse_header(data, path);
    PlyCounts counts;
    for (const Element& e : h.elements) {
        if (e.name == "vertex") counts.vertices = std::size_t(e.count);
        if (e.name == "face") counts.faces = std::size_t(e.count);
    }
    check_declared_counts(counts.vertices, counts.faces, data.size(), path);
    BodyWalker(data, h, path).walk();
    return counts;
}

}  // namespace stone
