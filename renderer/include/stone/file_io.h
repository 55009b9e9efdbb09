// Writing a file so that nothing is lost: the bytes go to a new file beside the target, checked
// through fsync and close, and are renamed over the target only when complete. A failure (a full
// disk, a file size limit, a missing folder) is a clear Error and leaves any old file as it was.
#pragma once

#include <string>
#include <string_view>

namespace stone {

// Throws stone::Error naming the path and the reason. The target must be a regular file or not
// exist yet: a device, FIFO or folder there is refused (a rename would replace it).
void write_file(const std::string& path, std::string_view bytes);

}  // namespace stone
