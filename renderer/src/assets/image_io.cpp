// Image files through stb_image / stb_image_write (libstb-dev); the only file that includes them.
#include "stone/assets/image_io.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <fstream>
#include <memory>

#include "stone/assets/file_io.h"
#include "stone/model/error.h"

namespace stone {

Texture load_texture(const std::string& path) {
    const std::optional<std::uint64_t> size = regular_file_size(path);
    if (!size) throw Error(path + ": texture not found");
    if (*size > kMaxTextureFileBytes)
        throw Error(path + ": file is " + std::to_string(*size) + " bytes, above the " +
                    std::to_string(kMaxTextureFileBytes) + "-byte limit for a texture");
    std::ifstream in(path, std::ios::binary);
    std::string bytes(std::size_t(*size), '\0');
    if (!in.read(bytes.data(), std::streamsize(bytes.size())))
        throw Error(path + ": cannot read texture");
    return decode_texture(bytes, path);
}

Texture decode_texture(const std::string& bytes, const std::string& name) {
    if (bytes.size() > kMaxTextureFileBytes)
        throw Error(name + ": image is " + std::to_string(bytes.size()) + " bytes, above the " +
                    std::to_string(kMaxTextureFileBytes) + "-byte limit for a texture");
    const auto* encoded = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int length = int(bytes.size());
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(encoded, length, &w, &h, &channels))
        throw Error(name + ": not a readable image (" + stbi_failure_reason() + ")");
    if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide)
        throw Error(name + ": image is " + std::to_string(w) + "x" + std::to_string(h) +
                    ", larger than the " + std::to_string(kMaxTextureSide) + "x" +
                    std::to_string(kMaxTextureSide) + " limit");
    if (std::uint64_t(w) * std::uint64_t(h) > kMaxTextureTexels)
        throw Error(name + ": image is " + std::to_string(w) + "x" + std::to_string(h) +
                    ", above the texture budget of " + std::to_string(kMaxTextureTexels) +
                    " texels (8192x8192)");
    std::unique_ptr<stbi_uc, void (*)(void*)> data(
        stbi_load_from_memory(encoded, length, &w, &h, &channels, 3), stbi_image_free);
    if (!data) throw Error(name + ": cannot decode image (" + stbi_failure_reason() + ")");
    Texture t;
    t.width = w;
    t.height = h;
    t.texels.resize(std::size_t(w) * h);
    const stbi_uc* rgb = data.get();
    for (std::size_t i = 0; i < t.texels.size(); ++i)
        t.texels[i] = std::uint32_t(rgb[3 * i]) | std::uint32_t(rgb[3 * i + 1]) << 8 |
                      std::uint32_t(rgb[3 * i + 2]) << 16;
    build_mips(t);
    return t;
}

void write_png(const std::string& path, const Image8& image) {
    // Encoded in memory, then written whole (stb's own file writer does not report short writes).
    std::string png;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   std::size_t(size));
    };
    if (!stbi_write_png_to_func(append, &png, image.width, image.height, 4, image.rgba.data(),
                                image.width * 4))
        throw Error("cannot write " + path + ": PNG encoding failed");
    write_file(path, png);
}

}  // namespace stone
