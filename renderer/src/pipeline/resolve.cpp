// Resolve: float values to 8-bit RGBA, one image per view, a rectangle at a time (a tile of a
// frame, or a whole Framebuffer).
#include "stone/pipeline/resolve.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "resolve_rect.h"
#include "shading_packet.h"
#include "stone/model/color.h"
#include "stone/model/math.h"

namespace stone {

namespace {

constexpr View kViews[] = {View::Color,    View::Normals, View::Depth, View::Overdraw,
                           View::Lighting, View::Uv,      View::Setup, View::Bins};

constexpr std::uint32_t kBlack = 0xFF000000u;  // opaque black as bytes R, G, B, A
// The depth view's mark for "nothing drawn" between resolve_rect and finish_depth: a signalling
// NaN payload, which no arithmetic produces.
constexpr std::uint32_t kNoDepth = 0x7FA0D0D0u;

// A colour as opaque 8-bit RGBA (bytes R, G, B, A) in one 32-bit word.
std::uint32_t rgba(glm::vec3 c) {
    const PackedColor p = pack_color(c);  // 0xAARRGGBB
    return (p & 0xFF00FF00u) | (p >> 16 & 0xFFu) | (p & 0xFFu) << 16;
}

// A linear colour sRGB-encoded, as rgba(linear_to_srgb(c)) gives it (exactly: by table).
std::uint32_t srgb_rgba(glm::vec3 c) {
    return 0xFF000000u | std::uint32_t(linear_to_srgb_byte(c.x)) |
           std::uint32_t(linear_to_srgb_byte(c.y)) << 8 |
           std::uint32_t(linear_to_srgb_byte(c.z)) << 16;
}

// The setup view's colour for a SetupCode: grey front faces, red back faces, blue clipped ones
// (purple when both), each triangle a shade of its own; yellow on the near plane's edges.
glm::vec3 setup_color(std::uint8_t code) {
    if (!(code & (kSetupFront | kSetupBack))) return glm::vec3(0.0f);
    if (code & kSetupNearEdge) return {1.0f, 0.9f, 0.1f};
    const float shade = 0.55f + 0.45f * float(code >> kSetupShadeShift) / 15.0f;
    const bool back = code & kSetupBack, clipped = code & kSetupClipped;
    const glm::vec3 base = back && clipped ? glm::vec3(0.75f, 0.3f, 0.9f)
                           : back          ? glm::vec3(0.9f, 0.25f, 0.2f)
                           : clipped       ? glm::vec3(0.25f, 0.45f, 0.95f)
                                           : glm::vec3(0.75f);
    return base * shade;
}

void put(std::uint8_t* out, std::uint32_t word) {
    std::memcpy(out, &word, 4);
}

// Eight colours c[0..kLanes) as rgba() packs them, with no branches: the main view is resolved
// every frame, and rgba's saturation compiled to branches that took 13 ns a pixel.
void put_lanes(std::uint32_t* out, const glm::vec3* c) {
    const Vec3Packet p = load_interleaved(c);
    const auto byte = [](Lanes v) {
        return __builtin_convertvector(saturate(v) * 255.0f + 0.5f, LaneInts);
    };
    const LaneInts words = byte(p.x) | byte(p.y) << 8 | byte(p.z) << 16 | std::int32_t(0xFF000000u);
    std::memcpy(out, &words, sizeof words);
}

// Eye distance from window depth for the GL projection: z_ndc = 2 d - 1,
// distance = 2 n f / (f + n - z_ndc (f - n)).
float linear_depth(float d, float n, float f) {
    const float zNdc = 2.0f * d - 1.0f;
    return 2.0f * n * f / (f + n - zNdc * (f - n));
}

// Source column (or row) of output pixel `o` of an image `out` wide sampling a frame `frame`
// wide: the frame pixel under the output pixel's centre.
int sample_of(int o, int frame, int out) {
    return int((2 * std::int64_t(o) + 1) * frame / (2 * std::int64_t(out)));
}

// The first output pixel whose sample is at or past frame pixel `p` (samples grow with o).
int first_sampling(int p, int frame, int out) {
    int o = int(std::max<std::int64_t>(0, std::int64_t(p) * out / frame - 1));
    while (o < out && sample_of(o, frame, out) < p) ++o;
    return o;
}

// `n` words of `word` from `out`, in blocks of a known length: a row of background is most of a
// sparse frame, and a fill of unknown length spends longer on its bounds and alignment than on
// its stores.
inline void fill_words(std::uint32_t* out, int n, std::uint32_t word) {
    for (; n >= 32; n -= 32, out += 32) std::fill_n(out, 32, word);
    if (n >= 16) {
        std::fill_n(out, 16, word);
        n -= 16;
        out += 16;
    }
    if (n >= 8) {
        std::fill_n(out, 8, word);
        n -= 8;
        out += 8;
    }
    std::fill_n(out, n, word);
}

// The full-size colour view: where rows hold values, display values packed eight pixels at a
// time or linear ones sRGB-encoded; the background elsewhere. (Streaming stores past the caches
// were tried here: no faster on the scenes, and slower on an empty frame, whose image stays in
// the cache.)
STONE_PACKET_CLONES void resolve_colors(const PixelRect& r, bool linear, Image8& image) {
    const std::uint32_t background = linear ? srgb_rgba(r.background) : rgba(r.background);
    if (r.blank) {
        for (int y = r.y0; y < r.y1; ++y)
            fill_words(reinterpret_cast<std::uint32_t*>(
                           &image.rgba[4 * (std::size_t(y) * std::size_t(image.width) + r.x0)]),
                       r.x1 - r.x0, background);
        return;
    }
    for (int y = r.y0; y < r.y1; ++y) {
        std::uint32_t* row = reinterpret_cast<std::uint32_t*>(
            &image.rgba[4 * (std::size_t(y) * std::size_t(image.width))]);
        const glm::vec3* color = &r.color[std::size_t(y - r.y0) * r.stride];
        const int begin = r.spanBegin ? std::clamp(r.spanBegin[y - r.y0], r.x0, r.x1) : r.x0;
        const int end = r.spanBegin ? std::clamp(r.spanEnd[y - r.y0], begin, r.x1) : r.x1;
        fill_words(row + r.x0, begin - r.x0, background);
        int x = begin;
        if (linear) {
            for (; x < end; ++x) row[x] = srgb_rgba(color[x - r.x0]);
        } else {
            for (; x + kLanes <= end; x += kLanes) put_lanes(row + x, &color[x - r.x0]);
            for (; x < end; ++x) row[x] = rgba(color[x - r.x0]);
        }
        fill_words(row + end, r.x1 - end, background);
    }
}

}  // namespace

const char* to_string(View view) {
    switch (view) {
        case View::Color:
            return "color";
        case View::Normals:
            return "normals";
        case View::Depth:
            return "depth";
        case View::Overdraw:
            return "overdraw";
        case View::Lighting:
            return "lighting";
        case View::Uv:
            return "uv";
        case View::Setup:
            return "setup";
        case View::Bins:
            return "bins";
    }
    return "color";
}

const char* stage_of(View view) {
    switch (view) {
        case View::Setup:
            return "primitive setup";
        case View::Bins:
            return "binning";
        case View::Overdraw:
            return "rasterizer";
        case View::Normals:
        case View::Lighting:
        case View::Uv:
            return "pixel stage";
        case View::Depth:
            return "output merge";
        case View::Color:
            return "output";
    }
    return "output";
}

std::optional<View> parse_view(const std::string& name) {
    for (View v : kViews)
        if (name == to_string(v)) return v;
    return std::nullopt;
}

std::uint32_t buffer_for_view(View view) {
    switch (view) {
        case View::Normals:
            return kBufferNormals;
        case View::Overdraw:
            return kBufferOverdraw;
        case View::Lighting:
            return kBufferLighting;
        case View::Uv:
            return kBufferUv;
        case View::Setup:
            return kBufferSetup;
        default:
            return 0;
    }
}

std::uint32_t buffers_for_views(std::uint32_t views) {
    std::uint32_t buffers = 0;
    for (View v : kViews)
        if (views & view_bit(v)) buffers |= buffer_for_view(v);
    return buffers;
}

std::uint32_t overdraw_color(std::uint16_t count) {
    static constexpr std::uint32_t kPalette[] = {0xFF000000u, 0xFF0000FFu, 0xFF00FF00u, 0xFFFFFF00u,
                                                 0xFFFF0000u};
    return kPalette[count < 4 ? count : 4];
}

void view_size(int frameWidth, int frameHeight, int width, int height, int& outWidth,
               int& outHeight) {
    outWidth = width > 0 && width < frameWidth ? width : frameWidth;
    outHeight = height > 0 && height < frameHeight ? height : frameHeight;
}

std::uint32_t color_word(glm::vec3 color, bool linear) {
    return linear ? srgb_rgba(color) : rgba(color);
}

void resolve_rect(const PixelRect& r, const FrameFormat& frame, View view, Image8& image,
                  DepthRange& range) {
    const bool fullSize = image.width == frame.width && image.height == frame.height;
    if (view == View::Color && fullSize) {
        resolve_colors(r, frame.linearColor, image);
        return;
    }
    const bool written = view == View::Color || view == View::Depth ||
                         (view == View::Normals && r.normal) ||
                         (view == View::Overdraw && r.overdraw) ||
                         (view == View::Lighting && r.lighting) || (view == View::Uv && r.uv) ||
                         (view == View::Setup && r.setup) || (view == View::Bins && r.binned);
    // The binning view's one colour for the whole rectangle.
    std::uint8_t bins[4] = {0, 0, 0, 255};
    if (view == View::Bins) magma(r.binShare, bins);
    std::uint32_t binWord;
    std::memcpy(&binWord, bins, 4);
    const auto encode = [&](glm::vec3 c) { return color_word(c, frame.linearColor); };
    // The word for frame pixel (x, y) of the rectangle.
    const auto word = [&](int x, int y) -> std::uint32_t {
        if (!written) return kBlack;
        const std::size_t i = std::size_t(y - r.y0) * r.stride + std::size_t(x - r.x0);
        const bool held = !r.spanBegin || (x >= r.spanBegin[y - r.y0] && x < r.spanEnd[y - r.y0]);
        const float depth = held ? r.depth[i] : 1.0f;
        switch (view) {
            case View::Color:
                return encode(held ? r.color[i] : r.background);
            case View::Normals:
                return depth < 1.0f ? rgba(r.normal[i] * 0.5f + 0.5f) : kBlack;
            case View::Depth: {
                if (!(depth < 1.0f)) return kNoDepth;
                const float d = linear_depth(depth, frame.nearPlane, frame.farPlane);
                range.add(d);
                std::uint32_t bits;
                std::memcpy(&bits, &d, 4);
                return bits;
            }
            case View::Overdraw:
                return rgba(unpack_color(overdraw_color(held ? r.overdraw[i] : 0)));
            case View::Lighting:
                return held ? encode(r.lighting[i]) : encode(glm::vec3(0.0f));
            case View::Uv: {
                if (!(depth < 1.0f)) return kBlack;
                const glm::vec2 uv = r.uv[i];
                return rgba({uv.x - std::floor(uv.x), uv.y - std::floor(uv.y), 0.0f});
            }
            case View::Setup:
                return held ? rgba(setup_color(r.setup[i])) : kBlack;
            case View::Bins:
                return binWord;
        }
        return kBlack;
    };
    if (fullSize) {
        for (int y = r.y0; y < r.y1; ++y) {
            std::uint8_t* row = &image.rgba[4 * (std::size_t(y) * std::size_t(image.width))];
            for (int x = r.x0; x < r.x1; ++x) put(row + 4 * x, word(x, y));
        }
        return;
    }
    const int ox0 = first_sampling(r.x0, frame.width, image.width);
    const int ox1 = first_sampling(r.x1, frame.width, image.width);
    const int oy1 = first_sampling(r.y1, frame.height, image.height);
    for (int oy = first_sampling(r.y0, frame.height, image.height); oy < oy1; ++oy) {
        const int y = sample_of(oy, frame.height, image.height);
        std::uint8_t* row = &image.rgba[4 * (std::size_t(oy) * std::size_t(image.width))];
        for (int ox = ox0; ox < ox1; ++ox)
            put(row + 4 * ox, word(sample_of(ox, frame.width, image.width), y));
    }
}

void finish_depth(Image8& image, const DepthRange& range, int y0, int y1) {
    const float lo = range.lo;
    const float span = range.hi > range.lo ? range.hi - range.lo : 1.0f;
    for (std::size_t i = std::size_t(y0) * image.width; i < std::size_t(y1) * image.width; ++i) {
        std::uint32_t bits;
        std::memcpy(&bits, &image.rgba[4 * i], 4);
        float d;
        std::memcpy(&d, &bits, 4);
        // Near is white, far is dark grey; the background stays black.
        put(&image.rgba[4 * i],
            bits == kNoDepth ? kBlack : rgba(glm::vec3(1.0f - 0.85f * (d - lo) / span)));
    }
}

STONE_PACKET_CLONES void upscale_bilinear(const Image8& from, Image8& to, int y0, int y1,
                                          const RowSpan* spans) {
    // Source position of output pixel o's centre: (o + 0.5) * from / to - 0.5, as a pair of
    // neighbouring source pixels and the weight of the second in 1/256.
    struct Tap {
        int a, b, weight;
    };
    const auto taps = [](int o, int fromSize, int toSize) {
        const double p = (double(o) + 0.5) * fromSize / toSize - 0.5;
        const int a = std::clamp(int(std::floor(p)), 0, fromSize - 1);
        const int b = std::min(a + 1, fromSize - 1);
        const int weight = p <= 0.0 ? 0 : std::clamp(int(std::lround((p - a) * 256.0)), 0, 256);
        return Tap{a, b, weight};
    };
    // Doubling, the taps above in integers: output 2k a quarter of the way from source k to
    // k - 1 (weight 192 on k; at k = 0, pixel 0 itself), 2k + 1 from k to k + 1 (weight 64).
    const auto doubled = [](int o, int fromSize) {
        const int k = o / 2;
        if (o % 2) return Tap{k, std::min(k + 1, fromSize - 1), 64};
        return k == 0 ? Tap{0, std::min(1, fromSize - 1), 0} : Tap{k - 1, k, 192};
    };
    // A pixel's four channels at once, two to a 32-bit word in 16-bit halves (each sum is at most
    // 255 * 256 + 128, so the halves never carry into each other), eight pixels to a vector.
    const auto blend = [](auto p, auto q, auto w) {
        const auto half = [&](int shift) {
            const auto a = (p >> shift) & 0x00FF00FFu, b = (q >> shift) & 0x00FF00FFu;
            return ((a * (256u - w) + b * w + 0x00800080u) >> 8 & 0x00FF00FFu) << shift;
        };
        return half(0) | half(8);
    };
    using Words = std::uint32_t __attribute__((vector_size(kLanes * 4)));
    // Doubling (render scale 1/2), every tap lies a quarter of the way from its nearer pixel to
    // the farther one, weight 64 of 256: the blend is then (3 near + far + 2) / 4 per channel,
    // which is the rounded-up mean of the nearer value and the rounded-down mean of the two. The
    // rounded-down mean is the complement of the rounded-up mean of the complements, so this loop
    // is two rounded-up means a byte, which the vectoriser turns into pavgb.
    const auto mean_up = [](unsigned a, unsigned b) { return std::uint8_t((a + b + 1u) >> 1); };
    const auto mean_down = [&](std::uint8_t a, std::uint8_t b) {
        return std::uint8_t(~mean_up(std::uint8_t(~a), std::uint8_t(~b)));
    };
    const auto quarter_bytes = [&](const std::uint8_t* nearer, const std::uint8_t* farther,
                                   std::uint8_t* out, std::size_t bytes) {
        for (std::size_t i = 0; i < bytes; ++i)
            out[i] = mean_up(nearer[i], mean_down(nearer[i], farther[i]));
    };
    // Both outputs between two pixels at once, a quarter of the way from each to the other: the
    // rounded-down mean is the same for the two.
    const auto quarter_bytes_both = [&](const std::uint8_t* p, const std::uint8_t* q,
                                        std::uint8_t* nearP, std::uint8_t* nearQ,
                                        std::size_t bytes) {
        for (std::size_t i = 0; i < bytes; ++i) {
            const std::uint8_t mean = mean_down(p[i], q[i]);
            nearP[i] = mean_up(p[i], mean);
            nearQ[i] = mean_up(q[i], mean);
        }
    };
    // The same blend for one pixel, in the 16-bit halves of `blend` (the row ends, where the loop
    // above costs more to set up than it saves).
    const auto quarter_pixel = [&](const std::uint8_t* nearer, const std::uint8_t* farther) {
        std::uint32_t n, f;
        std::memcpy(&n, nearer, 4);
        std::memcpy(&f, farther, 4);
        return blend(n, f, 64u);
    };
    // The column taps (none needed when doubling: see row_across).
    const bool doublingAcross = to.width == 2 * from.width;
    const bool doublingDown = to.height == 2 * from.height;
    std::vector<Tap> columns(doublingAcross ? 0 : std::size_t(to.width));
    for (std::size_t x = 0; x < columns.size(); ++x)
        columns[x] = taps(int(x), from.width, to.width);
    // Separable: a source row interpolated across (rounded to 8 bits), kept while consecutive
    // output rows read it; then each output row between two such rows.
    const std::size_t n = 4 * std::size_t(to.width);
    std::vector<std::uint8_t> across[2] = {std::vector<std::uint8_t>(n),
                                           std::vector<std::uint8_t>(n)};
    // [s]: the first output column whose first tap (reachedA) or second (reachedB) is source
    // column s or past it, s in [0, from.width] (the taps grow with the column).
    std::vector<int> reachedA, reachedB;
    if (spans && !doublingAcross) {
        reachedA.resize(std::size_t(from.width) + 1);
        reachedB.resize(std::size_t(from.width) + 1);
        int xa = 0, xb = 0;
        for (int source = 0; source <= from.width; ++source) {
            while (xa < to.width && columns[std::size_t(xa)].a < source) ++xa;
            while (xb < to.width && columns[std::size_t(xb)].b < source) ++xb;
            reachedA[std::size_t(source)] = xa;
            reachedB[std::size_t(source)] = xb;
        }
    }
    // The same for doubling's taps: column 2k + 1 is the first whose first tap is k (0 for 0),
    // 2k - 1 the first whose second is (0 for 0 and 1, the first column's taps being 0 and 1).
    // Selects rather than branches: the spans vary from row to row.
    const auto reached = [&](int source, bool second) {
        if (!doublingAcross) return (second ? reachedB : reachedA)[std::size_t(source)];
        int x = second ? 2 * source - 1 : 2 * source + 1;
        x = source <= int(second) ? 0 : x;
        return source >= from.width ? to.width : x;
    };
    // The output columns [left, right) that read a pixel within the spans of source rows [first,
    // last]; those left of it read only the pixels before the spans, those right of it only the
    // ones after (each row's one word on that side). Ends narrower than kShortest are left to
    // the blend: a fill costs more to set up than it saves there.
    constexpr int kShortest = 32;
    const auto reach = [&](int first, int last, int& left, int& right) {
        left = 0;
        right = to.width;
        if (!spans) return;
        int lo = from.width, hi = 0;
        for (int r = first; r <= last; ++r) {
            lo = std::min(lo, spans[r].begin);
            hi = std::max(hi, spans[r].end);
        }
        lo = std::clamp(lo, 0, from.width);
        hi = std::clamp(hi, 0, from.width);
        if (lo >= hi) {  // every row one word throughout: all of it filled
            left = right = to.width;
            return;
        }
        // Widened to whole groups of eight pixels, so the blends run in whole vectors.
        left = reached(lo, true) / kLanes * kLanes;
        right = std::min(to.width, (reached(hi, false) + kLanes - 1) / kLanes * kLanes);
        if (left < kShortest) left = 0;
        if (to.width - right < kShortest) right = to.width;
        right = std::max(left, right);
    };
    // Spans that leave every row of the band whole (a sky of stars) are dropped, so such a frame
    // pays for none of the above per row.
    const auto tap_of_row = [&](int y) {
        return doublingDown ? doubled(y, from.height) : taps(y, from.height, to.height);
    };
    if (spans && y0 < y1) {
        bool whole = true;
        for (int r = tap_of_row(y0).a; r <= tap_of_row(y1 - 1).b && whole; ++r) {
            int left, right;
            reach(r, r, left, right);
            whole = left == 0 && right == to.width;
        }
        if (whole) spans = nullptr;
    }
    int held[2] = {-1, -1};  // the source row each holds
    // Over the columns that the output rows reading it need: those that the spans of the row and
    // its neighbours reach (each output row reads two neighbouring rows).
    const auto row_across = [&](int sourceRow, int slot) {
        if (held[slot] == sourceRow) return;
        held[slot] = sourceRow;
        int left, right;
        reach(std::max(sourceRow - 1, 0), std::min(sourceRow + 1, from.height - 1), left, right);
        const std::uint8_t* in = &from.rgba[4 * std::size_t(sourceRow) * std::size_t(from.width)];
        std::uint8_t* out = across[slot].data();
        if (doublingAcross) {
            // Output 2k is a quarter of the way from source pixel k to k-1 (at k = 0, pixel 0
            // itself), output 2k+1 a quarter of the way from k to k+1 (the last, the last pixel):
            // the taps above, read contiguously.
            const int last = from.width - 1;
            const auto at = [&](int i) { return in + 4 * std::clamp(i, 0, last); };
            const auto pair = [&](int k) {
                const std::uint32_t even = quarter_pixel(at(k), at(k - 1));
                const std::uint32_t odd = quarter_pixel(at(k), at(k + 1));
                std::memcpy(out + 8 * k, &even, 4);
                std::memcpy(out + 8 * k + 4, &odd, 4);
            };
            // Eight pixels k..k+7 at a time (reading k-1..k+8), the last eight overlapping the
            // ones before them rather than left to the pixel-by-pixel form.
            static_assert(kLanes == 8);
            const auto eight = [&](int k) {
                std::uint8_t even[sizeof(Words)], odd[sizeof(Words)];
                const std::uint8_t* p = in + 4 * k;  // 1 <= k, k + 8 <= last: no clamps
                quarter_bytes(p, p - 4, even, sizeof even);
                quarter_bytes(p, p + 4, odd, sizeof odd);
                Words e, o;
                std::memcpy(&e, even, sizeof e);
                std::memcpy(&o, odd, sizeof o);
                const Words lo = __builtin_shufflevector(e, o, 0, 8, 1, 9, 2, 10, 3, 11);
                const Words hi = __builtin_shufflevector(e, o, 4, 12, 5, 13, 6, 14, 7, 15);
                std::memcpy(out + 8 * k, &lo, sizeof lo);
                std::memcpy(out + 8 * k + sizeof lo, &hi, sizeof hi);
            };
            // Source pixels [k, end) make outputs [2k, 2 end); the first and the last pixel
            // (whose neighbours clamp) and runs shorter than eight go pixel by pixel.
            int k = left / 2, end = (right + 1) / 2;
            if (k == 0 && k < end) pair(k++);
            if (end == last + 1 && k < end) pair(--end);
            if (end - k < kLanes) {
                for (; k < end; ++k) pair(k);
                return;
            }
            for (; k + kLanes <= end; k += kLanes) eight(k);
            if (k < end) eight(end - kLanes);
            return;
        }
        int x = left;
        for (; x + kLanes <= right; x += kLanes) {
            Words p, q, w;
            for (int i = 0; i < kLanes; ++i) {
                const Tap& c = columns[std::size_t(x + i)];
                std::uint32_t pa, pb;
                std::memcpy(&pa, in + 4 * c.a, 4);
                std::memcpy(&pb, in + 4 * c.b, 4);
                p[i] = pa;
                q[i] = pb;
                w[i] = std::uint32_t(c.weight);
            }
            const Words v = blend(p, q, w);
            std::memcpy(out + 4 * x, &v, sizeof v);
        }
        for (; x < right; ++x) {
            const Tap& c = columns[std::size_t(x)];
            std::uint32_t p, q;
            std::memcpy(&p, in + 4 * c.a, 4);
            std::memcpy(&q, in + 4 * c.b, 4);
            const std::uint32_t w = std::uint32_t(c.weight);
            const std::uint32_t v = blend(p, q, w);
            std::memcpy(out + 4 * x, &v, 4);
        }
    };
    const auto output_row = [&](int y) {
        return &to.rgba[4 * std::size_t(y) * std::size_t(to.width)];
    };
    for (int y = y0; y < y1; ++y) {
        const Tap row = tap_of_row(y);
        int left, right;
        reach(row.a, row.b, left, right);
        // Slots by source row parity, so that the next output row finds its rows held.
        row_across(row.a, row.a & 1);
        row_across(row.b, row.b & 1);
        const std::uint32_t w = std::uint32_t(row.weight);
        std::uint8_t* out = output_row(y);
        // Columns [x0, x1) of an output row from source column `x`'s words in the two rows,
        // blended by weight `weight` (the rule that doubling's byte means below follow).
        const auto fill = [&](std::uint8_t* dest, std::uint32_t weight, int x, int x0, int x1) {
            if (x0 >= x1) return;
            const std::size_t rowBytes = 4 * std::size_t(from.width);
            std::uint32_t t, b;
            std::memcpy(&t, &from.rgba[std::size_t(row.a) * rowBytes + 4 * std::size_t(x)], 4);
            std::memcpy(&b, &from.rgba[std::size_t(row.b) * rowBytes + 4 * std::size_t(x)], 4);
            fill_words(reinterpret_cast<std::uint32_t*>(dest) + x0, x1 - x0, blend(t, b, weight));
        };
        const auto ends = [&](std::uint8_t* dest, std::uint32_t weight) {
            fill(dest, weight, 0, 0, left);
            fill(dest, weight, from.width - 1, right, to.width);
        };
        ends(out, w);
        // Bytes [first, last) between the rows interpolated across.
        const std::size_t first = 4 * std::size_t(left), last = 4 * std::size_t(right);
        const std::uint8_t* top = across[row.a & 1].data();
        const std::uint8_t* bottom = across[row.b & 1].data();
        if (doublingDown && w == 64 && y + 1 < y1) {
            // Output rows 2k + 1 and 2k + 2 lie between source rows k and k + 1, a quarter of
            // the way from each: the one below (weight 192) in the same pass.
            std::uint8_t* below = output_row(++y);
            ends(below, 192u);
            quarter_bytes_both(top + first, bottom + first, out + first, below + first,
                               last - first);
            continue;
        }
        if (doublingDown) {
            // The weight is 0 (the first row), 64 (the nearer row on top) or 192 (at the
            // bottom).
            const bool topNearer = w <= 64;
            const std::uint8_t* nearer = topNearer ? top : bottom;
            const std::uint8_t* farther = topNearer ? bottom : top;
            if (w == 0) farther = nearer;
            quarter_bytes(nearer + first, farther + first, out + first, last - first);
            continue;
        }
        // Eight pixels at a time; where the two rows agree (the background, a flat surface) the
        // output is that row, copied.
        std::size_t i = first;
        for (; i + sizeof(Words) <= last; i += sizeof(Words)) {
            Words t, b;
            std::memcpy(&t, top + i, sizeof t);
            std::memcpy(&b, bottom + i, sizeof b);
            const bool any = std::memcmp(top + i, bottom + i, sizeof t) != 0;
            const Words v = any ? blend(t, b, w) : t;
            std::memcpy(out + i, &v, sizeof v);
        }
        for (; i < last; i += 4) {
            std::uint32_t t, b;
            std::memcpy(&t, top + i, 4);
            std::memcpy(&b, bottom + i, 4);
            const std::uint32_t v = blend(t, b, w);
            std::memcpy(out + i, &v, 4);
        }
    }
}

Image8 resolve(const Framebuffer& fb, View view, int width, int height) {
    Image8 image;
    view_size(fb.width, fb.height, width, height, image.width, image.height);
    image.rgba.resize(4 * std::size_t(image.width) * std::size_t(image.height));
    const PixelRect rect{.x0 = 0,
                         .y0 = 0,
                         .x1 = fb.width,
                         .y1 = fb.height,
                         .stride = std::size_t(fb.width),
                         .color = fb.color.data(),
                         .depth = fb.depth.data(),
                         .normal = fb.normal.empty() ? nullptr : fb.normal.data(),
                         .overdraw = fb.overdraw.empty() ? nullptr : fb.overdraw.data(),
                         .lighting = fb.lighting.empty() ? nullptr : fb.lighting.data(),
                         .uv = fb.uv.empty() ? nullptr : fb.uv.data(),
                         .setup = fb.setup.empty() ? nullptr : fb.setup.data()};
    const FrameFormat format{fb.width, fb.height, fb.linearColor, fb.nearPlane, fb.farPlane};
    DepthRange range;
    resolve_rect(rect, format, view, image, range);
    if (view == View::Depth) finish_depth(image, range, 0, image.height);
    return image;
}

}  // namespace stone
