// Files in and out. Every path the project reads is checked to be a regular file first (a FIFO,
// device or socket would block or mislead a reader). Writing loses nothing: the bytes go to a new
// file beside the target, checked through fsync and close, and are renamed over the target only
// when complete. A failure (a full disk, a file size limit, a missing folder) is a clear Error and
// leaves any old file as it was.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace stone {

// The size of the file at `path`, or nothing when there is none. Throws stone::Error naming the
// path when something else is there: a folder, a FIFO, a device or a socket.
std::optional<std::uint64_t> regular_file_size(const std::string& path);

// Throws stone::Error naming the path and the reason. The target must be a regular file or not
// exist yet: a device, FIFO or folder there is refused (a rename would replace it).
void write_file(const std::string& path, std::string_view bytes);

}  // namespace stone
