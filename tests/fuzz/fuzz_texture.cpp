// Image files through the texture loader (stb_image): refuse or decode, within the size limit.
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "stone/assets/image_io.h"
#include "stone/model/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = stone::fuzz::write_input(data, size, ".png");
    try {
        const stone::Texture t = stone::load_texture(path);
        if (t.texels.size() != std::size_t(t.width) * std::size_t(t.height)) __builtin_trap();
    } catch (const stone::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}
