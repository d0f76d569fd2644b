#ifndef ISUBD_IO_PLY_CHECK_H
#define ISUBD_IO_PLY_CHECK_H

#include <istream>
#include <string>

namespace isubd {
namespace io {
namespace internal {

/// Checks a PLY file, header and body, before OpenMesh reads it, because OpenMesh trusts
/// it: it reads the body as a stream of tokens (or bytes) and takes whatever lands where it
/// expects a face's vertex count for one, so a single stray value can make it read 2^32
/// indices; a malformed header line makes its parser loop for ever; and element counts are
/// reserved up front (a 40-byte file that claims 3e9 vertices asks for 36 GB). So the file
/// is checked against a model of what OpenMesh 9 will read, and refused (std::runtime_error,
/// "name:line: reason") wherever the two could disagree: a header off the grammar, counts
/// beyond the bytes that follow, a row with more or fewer values than declared, a value the
/// C++ stream extractors would split or fail on, an index out of range, a list OpenMesh
/// skips, a binary type it does not convert, a binary body it would start at another byte.
/// Leaves `in` where it was.
void CheckPlyFile(std::istream& in, const std::string& name);

} // namespace internal
} // namespace io
} // namespace isubd

#endif // ISUBD_IO_PLY_CHECK_H
