#pragma once
/// \file meshemd.h
/// Umbrella header of the meshemd library.
#include "meshemd/core/errors.h"
#include "meshemd/core/mesh.h"
#include "meshemd/core/signal.h"
#include "meshemd/generators/generators.h"
#include "meshemd/io/mesh_io.h"
#include "meshemd/operators/cotan_laplacian.h"
#include "meshemd/operators/kring.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/operators/topology.h"
#include "meshemd/operators/vertex_normals.h"
#include "meshemd/operators/voronoi_areas.h"
#include "meshemd/reconstruct/reconstruct.h"
#include "meshemd/solver/cholesky.h"
#include "meshemd/util/colormap.h"
#include "meshemd/util/progress.h"
