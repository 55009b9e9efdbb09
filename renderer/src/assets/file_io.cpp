// Complete-or-nothing file writes: a temporary file in the target's folder, renamed over it.
#include "stone/assets/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "stone/model/error.h"

namespace stone {

namespace {

std::string reason(int error) {
    return std::strerror(error);
}

const char* kind_of(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
    if (S_ISSOCK(mode)) return "a socket";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
    return "not a regular file";
}

// A name beside `path` that no other writer (thread or process) picks.
std::string temporary_name(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    return path + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

std::optional<std::uint64_t> regular_file_size(const std::string& path) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) return std::nullopt;
    if (!S_ISREG(st.st_mode))
        throw Error(path + ": is " + std::string(kind_of(st.st_mode)) +
                    ", not a regular file; refused");
    return std::uint64_t(st.st_size);
}

void write_file(const std::string& path, std::string_view bytes) {
    struct stat st {};
    if (stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw Error("cannot write " + path + ": not a regular file");
    const std::string tmp = temporary_name(path);
    const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) throw Error("cannot write " + path + ": " + reason(errno));
    int error = 0;
    for (std::size_t done = 0; done < bytes.size() && !error;) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
            error = n < 0 ? errno : ENOSPC;
        else
            done += std::size_t(n);
    }
    // A full disk may only show when the data reaches it.
    if (!error && fsync(fd) != 0 && errno != EINVAL) error = errno;
    if (close(fd) != 0 && !error) error = errno;
    if (!error && std::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
    if (error) {
        unlink(tmp.c_str());
        throw Error("cannot write " + path + ": " + reason(error));
    }
}

}  // namespace stone
