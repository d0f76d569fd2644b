// libFuzzer target for the dependency-free stencil reader: any bytes must give either a
// valid table (which is then applied) or an error, never a crash, a hang or a huge
// allocation. Run by scripts/fuzz.sh (clang, -fsanitize=fuzzer,address,undefined).

#include "stencilReader.h"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    isubd_reader::StencilFile table;
    std::string error;
    if (!isubd_reader::ReadStencilMemory(data, size, table, error)) {
        return 0;
    }
    if (table.numControlVertices > (1u << 20) || table.numStencils > (1u << 20)) {
        return 0;
    }
    std::vector<float> control(3 * static_cast<std::size_t>(table.numControlVertices), 1.0f);
    std::vector<float> out(3 * static_cast<std::size_t>(table.numStencils));
    isubd_reader::ApplyStencils(table, control.data(), 3, out.data());
    for (const isubd_reader::FVarChannel& c : table.channels) {
        if (c.numControlVertices > (1u << 20) || c.numStencils > (1u << 20)) {
            continue;
        }
        std::vector<float> values(2 * static_cast<std::size_t>(c.numControlVertices), 0.5f);
        std::vector<float> refined(2 * static_cast<std::size_t>(c.numStencils));
        isubd_reader::ApplyStencils(c, values.data(), 2, refined.data());
    }
    return 0;
}
