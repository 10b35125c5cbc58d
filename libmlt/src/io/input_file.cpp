// InputFileProblem: the one check every loader makes before it opens a file.

#include "mlt/io/input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace mlt {

std::string FormatBytes(uint64_t bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
    double x = double(bytes);
    int u = 0;
    while (x >= 1024 && u < 4) {
        x /= 1024;
        ++u;
    }
    char text[32];
    std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.3g %s", x, units[u]);
    return text;
}

std::string InputFileProblem(const std::string& path, uint64_t maxBytes,
                             uint64_t* bytes) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0)
        return errno == ENOENT ? "no such file" : std::strerror(errno);
    if (S_ISDIR(st.st_mode)) return "it is a directory";
    if (!S_ISREG(st.st_mode)) return "not a regular file";
    const uint64_t size = uint64_t(st.st_size);
    if (bytes) *bytes = size;
    if (size > maxBytes)
        return FormatBytes(size) + " is larger than the limit of " +
               FormatBytes(maxBytes);
    return "";
}

}  // namespace mlt
