#ifndef ISUBD_VIEWER_ENUM_NAMES_H
#define ISUBD_VIEWER_ENUM_NAMES_H

#include <cstddef>
#include <stdexcept>
#include <string>

namespace isubd {
namespace viewer {

/// The value of `values` whose getName() is `name`; otherwise std::invalid_argument
/// "<option> '<name>': expected a, b or c", in the order given.
template <class E, std::size_t N>
E ParseEnumName(const char* option, const std::string& name, const E (&values)[N],
                const char* (*getName)(E)) {
    std::string expected;
    for (std::size_t i = 0; i < N; ++i) {
        if (name == getName(values[i])) {
            return values[i];
        }
        expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(getName(values[i]));
    }
    throw std::invalid_argument(std::string(option) + " '" + name + "': expected " + expected);
}

} // namespace viewer
} // namespace isubd

#endif // ISUBD_VIEWER_ENUM_NAMES_H
