#ifndef ISUBD_VIEWER_VIEWER_MODEL_H
#define ISUBD_VIEWER_VIEWER_MODEL_H

#include "isubd/tools/schemeOptions.h"
#include "isubd/tools/tableJob.h"

#include "isubd/far/limitStencilTable.h"
#include "isubd/far/stencilTable.h"
#include "isubd/osd/evaluator.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace isubd {
namespace viewer {

/// Where the shading normals come from.
enum class NormalSource {
    Limit, ///< the limit surface's: a limit stencil table's tangents (docs/limit.md)
    Faces, ///< area-weighted normals of the refined mesh's faces
};
/// "limit" or "faces"; throws std::invalid_argument otherwise.
NormalSource ParseNormalSource(const std::string& name);
const char* GetNormalSourceName(NormalSource source);

/// What the viewer shows: a mesh file, a scheme with a tension scale, and a level.
struct ViewerSettings {
    tools::TableJobOptions job; ///< job.levels is the level shown; 0 shows the control mesh
    int tensionPercent = 100;   ///< scales the scheme's tensions (lagrange A_s, kobbelt omega)
    osd::EvaluatorKind evaluator = osd::EvaluatorKind::Isubd;
    /// Limit normals need a refined level; the control mesh (level 0) takes the faces'.
    NormalSource normals = NormalSource::Limit;
    /// Points scattered at random on the limit surface (limit stencils at locations,
    /// docs/limit.md), as OpenSubdiv's glEvalLimit example scatters particles; 0: none.
    int scatter = 0;
    std::uint64_t scatterSeed = 1;
};

/// The scheme options with the tension scale applied: lagrange tensions (default or given)
/// and kobbelt's omega are multiplied by tensionPercent / 100, exactly. Throws
/// std::invalid_argument for bad options.
tools::SchemeCliOptions GetScaledSchemeOptions(const ViewerSettings& settings);

/// One line describing the scheme, e.g. "lagrange 2x2-ary 4x4-point, tension x1.00".
std::string DescribeScheme(const ViewerSettings& settings);

/// \brief The refined mesh the viewer draws, and the stencil table behind it.
///
/// Build() makes the table once per (mesh, scheme, level); Evaluate() applies it to the
/// current control points, as a renderer would each frame, and recomputes the normals:
/// with limit normals the table is a limit stencil table (positions and tangents in one
/// evaluation), else a vertex table and the faces' normals.
class ViewerModel {
public:
    /// Reads the mesh and builds the table. Throws std::exception with a one-line reason;
    /// the model is unchanged then.
    void Build(const ViewerSettings& settings);

    /// Refined positions from the control points through the stencil table; returns the
    /// evaluation time in milliseconds (the table application, not the normals).
    double Evaluate(osd::EvaluatorKind evaluator);

    /// Moves the control points off their rest positions by a travelling wave along their
    /// normals (time in seconds; 0 restores them), to show that editing stays interactive.
    void Deform(double time);

    const std::vector<float>& GetPositions() const { return _positions; }
    const std::vector<float>& GetNormals() const { return _normals; }
    const std::vector<unsigned>& GetTriangles() const { return _triangles; }
    const std::vector<unsigned>& GetEdges() const { return _edges; }
    /// The shown mesh's faces (quads at levels >= 1), by vertex.
    const std::vector<int>& GetFaceVertices() const { return _faceVertices; }
    const std::vector<float>& GetCagePositions() const { return _control; }
    /// The scattered points, lifted off the surface along its normal by a 500th of the
    /// bounding box's diagonal so that the surface does not hide them; empty without scatter.
    const std::vector<float>& GetScatterPositions() const { return _scatterPoints; }
    /// Their location table (stencil i: scattered point i); null without scatter.
    const far::LimitStencilTable* GetScatterTable() const { return _scatterTable.get(); }
    const std::vector<unsigned>& GetCageEdges() const { return _cageEdges; }
    int GetNumFaces() const { return _numFaces; }
    int GetLevel() const { return _level; }
    /// Bounds of the control points at rest.
    void GetBounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const;
    /// The vertex table (face normals) or the limit table (limit normals); null at level 0.
    const far::StencilTable* GetStencilTable() const { return _table.get(); }
    const far::LimitStencilTable* GetLimitStencilTable() const { return _limitTable.get(); }
    /// The normals shown (limit only at levels >= 1).
    NormalSource GetNormalSource() const {
        return _limitTable ? NormalSource::Limit : NormalSource::Faces;
    }

private:
    void ComputeNormals();
    // The scattered points' table, from the job's refiner (level 0 is all it reads).
    void BuildScatter(const ViewerSettings& settings, const tools::TableJob& job);

    int _level = 0, _numFaces = 0;
    std::unique_ptr<far::StencilTable> _table;                // null at level 0
    std::unique_ptr<osd::StencilTableEvaluation> _evaluation; // of _table, kept across frames
    std::unique_ptr<far::LimitStencilTable> _limitTable;      // with limit normals
    osd::LimitEvaluation _limit;
    std::unique_ptr<far::LimitStencilTable> _scatterTable;
    std::vector<float> _scatterPoints;
    float _scatterLift = 0;
    std::vector<float> _rest, _control, _restNormals;
    std::vector<float> _positions, _normals;
    std::vector<int> _faceSizes, _faceVertices; // of the shown mesh
    std::vector<unsigned> _triangles, _edges, _cageEdges;
};

} // namespace viewer
} // namespace isubd

#endif // ISUBD_VIEWER_VIEWER_MODEL_H
