#include "isubd/io/atomicFile.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

namespace isubd {
namespace io {

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary) {
    // Same directory, so that rename() stays on one file system and is atomic.
    const std::string temp = path + ".tmp." + std::to_string(static_cast<long>(getpid()));
    try {
        std::ofstream out(temp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
        if (!out) {
            throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
        }
        write(out);
        out.flush();
        if (!out) {
            throw std::runtime_error(path + ": write failed");
        }
        out.close();
        if (std::rename(temp.c_str(), path.c_str()) != 0) {
            throw std::runtime_error(path + ": cannot rename temporary file (" +
                                     std::strerror(errno) + ")");
        }
    } catch (...) {
        std::remove(temp.c_str());
        throw;
    }
}

} // namespace io
} // namespace isubd
