// Complete-or-nothing writes: the new content whole, or the old file untouched and a clear error.
#include "stone/assets/file_io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <functional>

#include "stone/assets/image_io.h"
#include "stone/assets/mesh_io.h"
#include "stone/assets/scene_io.h"
#include "stone/model/error.h"
#include "stone/model/texture.h"
#include "temp_dir.h"

namespace stone {
namespace {

// Nothing but the named files is left in the folder (no temporary file).
std::vector<std::string> names_in(const test::TempDir& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(FileWrite, WritesTheWholeContentAndReplacesTheOldFile) {
    test::TempDir dir;
    const std::string path = dir.file("a.txt");
    write_file(path, "first");
    EXPECT_EQ(test::read_file(path), "first");
    const std::string big(3 << 20, 'x');
    write_file(path, big);
    EXPECT_EQ(test::read_file(path), big);
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"a.txt"});
}

// A file size limit stands in for a full disk: the write fails part-way.
TEST(FileWrite, AFailedWriteLeavesTheOldFileAndNoTemporary) {
    test::TempDir dir;
    const std::string path = dir.file("image.png");
    write_file(path, "the old image");
    rlimit old{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
    const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = old;
    small.rlim_cur = 4096;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    const std::string message = message_of([&] { write_file(path, std::string(100000, 'y')); });
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, oldHandler);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("too large"), std::string::npos) << message;
    EXPECT_EQ(test::read_file(path), "the old image");
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"image.png"});
}

TEST(FileWrite, RefusesWhatIsNotARegularFileAndAMissingFolder) {
    EXPECT_NE(message_of([] { write_file("/dev/full", "x"); }).find("not a regular file"),
              std::string::npos);
    EXPECT_NE(message_of([] {
                  write_png("/dev/full", Image8{1, 1, {0, 0, 0, 255}});
              }).find("/dev/full: not a regular file"),
              std::string::npos);
    test::TempDir dir;
    EXPECT_NE(message_of([&] { write_file(dir.path(), "x"); }).find("not a regular file"),
              std::string::npos);
    const std::string missing = dir.file("no/such/folder/a.png");
    EXPECT_NE(message_of([&] { write_file(missing, "x"); }).find(missing), std::string::npos);
}

// Inputs that are not files are refused at once, naming the path and what is there, where a
// reader would block (a FIFO waits for a writer) or read forever (a device).
TEST(FileRead, RefusesFifosDevicesAndFoldersAtOnce) {
    test::TempDir dir;
    const std::string fifo = dir.file("pipe");
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    for (const char* ext : {".obj", ".off", ".ply", ".png", ".json"}) {
        const std::string path = fifo + ext;
        ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
        const std::string message = message_of([&] {
            if (std::string(ext) == ".png")
                load_texture(path);
            else if (std::string(ext) == ".json")
                load_scene(path);
            else
                load_mesh(path);
        });
        EXPECT_NE(message.find(path + ": is a FIFO"), std::string::npos) << message;
    }
    EXPECT_NE(message_of([] { load_texture("/dev/zero"); }).find("/dev/zero: is a device"),
              std::string::npos);
    EXPECT_NE(message_of([] { load_scene("/dev/null"); }).find("/dev/null: is a device"),
              std::string::npos);
    EXPECT_NE(message_of([&] { load_texture(dir.path()); }).find("is a folder"), std::string::npos);
    EXPECT_EQ(regular_file_size(dir.file("none")), std::nullopt);
    write_file(dir.file("five"), "12345");
    EXPECT_EQ(regular_file_size(dir.file("five")), 5u);
}

// The texture budget is checked from the header: a PNG that declares a huge image (and holds no
// pixels at all) is refused by its size, not by failing to decode; at the budget the decoder is
// reached (and fails: there is no image data).
TEST(FileRead, ATextureAboveTheBudgetIsRefusedBeforeDecoding) {
    test::TempDir dir;
    const auto header_only_png = [&](std::uint32_t w, std::uint32_t h) {
        std::string png = "\x89PNG\r\n\x1a\n";
        const auto be32 = [&](std::uint32_t v) {
            for (int shift = 24; shift >= 0; shift -= 8) png += char((v >> shift) & 0xFF);
        };
        be32(13);
        png += "IHDR";
        be32(w);
        be32(h);
        png += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB
        be32(0);                                        // CRC (not checked by the reader)
        be32(0);
        png += "IEND";
        be32(0);
        const std::string path = dir.file(std::to_string(w) + "x" + std::to_string(h) + ".png");
        write_file(path, png);
        return path;
    };
    const std::string huge = header_only_png(16384, 16384);
    EXPECT_NE(message_of([&] { load_texture(huge); }).find("above the texture budget"),
              std::string::npos);
    const std::string over = header_only_png(8192, 8193);
    EXPECT_NE(message_of([&] { load_texture(over); }).find("above the texture budget"),
              std::string::npos);
    const std::string at = message_of([&] { load_texture(header_only_png(8192, 8192)); });
    EXPECT_EQ(at.find("budget"), std::string::npos) << at;
    EXPECT_NE(at.find("cannot decode"), std::string::npos) << at;
}

}  // namespace
}  // namespace stone
