#ifndef ISUBD_IO_OFF_CHECK_H
#define ISUBD_IO_OFF_CHECK_H

#include <istream>
#include <string>

namespace isubd {
namespace io {
namespace internal {

/// Checks an OFF file, header and body, before OpenMesh reads it, for the reasons and
/// against the kind of model CheckPlyFile() describes (plyCheck.h): refused
/// (std::runtime_error, "name:line: reason") are a keyword off OpenMesh's grammar, counts
/// beyond the bytes that follow, a row with more or fewer values than OpenMesh will take
/// from it, a value the C++ stream extractors would split or fail on, an index out of
/// range. Binary OFF is refused. Leaves `in` where it was.
void CheckOffFile(std::istream& in, const std::string& name);

} // namespace internal
} // namespace io
} // namespace isubd

#endif // ISUBD_IO_OFF_CHECK_H
