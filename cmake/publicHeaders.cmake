# isubd's public headers, lowest layer first: these are installed, and nothing else is.
# (Paths under src/isubd/, or stencils/ for the scheme catalogue.) The headers a renderer
# needs are in ISUBD_RENDERER_HEADERS too: tests/rendererHeadersTest.cmake checks that they
# pull in neither GMP nor OpenMesh.
set(ISUBD_RENDERER_HEADERS
    topology/meshTopology.h
    stencils/point.h
    stencils/scheme.h
    stencils/kobbelt.h
    stencils/lagrangeSurface.h
    far/refiner.h
    far/primvarRefiner.h
    far/stencilTable.h
    far/stencilTableFactory.h
    osd/evaluator.h
    osd/stencilEvaluator.h
    io/stencilReader.h)
set(ISUBD_PUBLIC_HEADERS
    mask/rational.h
    mask/laurentPolynomial.h
    mask/lagrangeMask.h
    topology/quadTopology.h
    topology/quadRefinement.h
    topology/meshTopology.h
    topology/faceVarying.h
    stencils/point.h
    stencils/sparseStencil.h
    stencils/endMode.h
    stencils/scheme.h
    stencils/lagrangeCurve.h
    stencils/lagrangeSurface.h
    stencils/kobbelt.h
    stencils/schemeRegistry.h
    far/refiner.h
    far/primvarRefiner.h
    far/stencilTable.h
    far/stencilTableFactory.h
    far/farTopology.h
    osd/evaluator.h
    osd/stencilEvaluator.h
    io/polygonMesh.h
    io/shapes.h
    io/meshIO.h
    io/stencilFile.h
    io/stencilReader.h
    analysis/analysis.h
    analysis/subdivisionMatrix.h)
