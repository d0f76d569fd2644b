#ifndef ISUBD_OSD_EVALUATOR_H
#define ISUBD_OSD_EVALUATOR_H

#include "isubd/far/limitStencilTable.h"
#include "isubd/far/stencilTable.h"

#include <memory>
#include <vector>

namespace isubd {
namespace osd {

/// The evaluators that apply a stencil table.
enum class EvaluatorKind {
    OsdCpu,          ///< OpenSubdiv::Osd::CpuEvaluator on Osd::CpuVertexBuffer
    OsdOmp,          ///< OpenSubdiv::Osd::OmpEvaluator on Osd::CpuVertexBuffer
    FarUpdateValues, ///< Far::StencilTable::UpdateValues
    Isubd,           ///< isubd's StencilEvaluator, all cores
};

/// "osd-cpu", "osd-omp", "far" or "isubd" (tools::GetEvaluatorNames() parses them).
const char* GetEvaluatorName(EvaluatorKind kind);

/// \brief Applies a table to control points of `dim` floats each, through the chosen
/// evaluator, and returns the points of every vertex the table holds, in table order
/// (control-vertex stencils included when the table has them).
///
/// A per-level (cascading) table is evaluated level by level into one buffer that holds
/// the control points and every level, as such tables require; the result is then the
/// part after the control points.
std::vector<float> EvaluateStencils(const far::StencilTable& table, EvaluatorKind kind,
                                    const std::vector<float>& controlPoints, int dim = 3);

/// Limit positions and the two tangents, dim floats per vertex each.
struct LimitEvaluation {
    std::vector<float> positions, du, dv;
};

/// \brief Applies a limit stencil table (far::LimitStencilTableFactory) through the chosen
/// evaluator: Osd::CpuEvaluator and Osd::OmpEvaluator with their du/dv outputs, Far's
/// UpdateValues and UpdateDerivs, or isubd's StencilEvaluator (one pass per output).
LimitEvaluation EvaluateLimitStencils(const far::LimitStencilTable& table, EvaluatorKind kind,
                                      const std::vector<float>& controlPoints, int dim = 3);

/// \brief EvaluateStencils for a table applied again and again (a renderer animating its
/// control points): the vertex buffer is made once, not on every call.
class StencilTableEvaluation {
public:
    /// The table must outlive this object.
    explicit StencilTableEvaluation(const far::StencilTable& table, int dim = 3);
    ~StencilTableEvaluation();
    StencilTableEvaluation(const StencilTableEvaluation&) = delete;
    StencilTableEvaluation& operator=(const StencilTableEvaluation&) = delete;

    /// As EvaluateStencils, into `refined` (resized to the table's stencils x dim).
    void Evaluate(EvaluatorKind kind, const std::vector<float>& controlPoints,
                  std::vector<float>& refined);

private:
    struct Buffer;
    const far::StencilTable& _table;
    int _dim, _dstBase;
    std::unique_ptr<Buffer> _buffer;
};

} // namespace osd
} // namespace isubd

#endif // ISUBD_OSD_EVALUATOR_H
