#ifndef ISUBD_IO_ATOMIC_FILE_H
#define ISUBD_IO_ATOMIC_FILE_H

#include <functional>
#include <ostream>
#include <string>

namespace isubd {
namespace io {

/// Writes `path` through `write` into a temporary file beside it, then renames it into
/// place, so that a failure (an exception from `write`, a full disk) leaves no partial file
/// and an existing file untouched. Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary = false);

} // namespace io
} // namespace isubd

#endif // ISUBD_IO_ATOMIC_FILE_H
