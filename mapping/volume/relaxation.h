#pragma once
// Steps v2 and v6 of the paper: move every free vertex to the centroid of
// its polyhedron (the average of its link vertices) "until nothing moves".
// The fixed point of those sweeps is the discrete harmonic map with uniform
// weights: for every free v, deg(v) x_v - sum of neighbours x_w = 0, with the
// fixed vertices as boundary values. It is solved here directly, as a sparse
// symmetric positive definite system (conjugate gradient with Eigen's
// incomplete Cholesky preconditioner, the three coordinates concurrently),
// instead of by sweeps; the result is the same fixed point, reached in a
// fraction of the time.
//
// Relaxation proposes positions in binary64: it may invert tets (the paper
// says so and corrects them in v3/v7). The exact census after the stage is
// the caller's business (the pipeline runs it between stages).

#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

struct RelaxationOptions {
  double tolerance = 1e-10;     ///< relative residual of the solve
  int max_iterations = 2000;    ///< conjugate-gradient iterations
  /// Threads (0: every core): the link rows, and the three coordinates
  /// solved concurrently; the result does not depend on it.
  unsigned threads = 1;
};

struct RelaxationReport {
  std::size_t free_vertices = 0;
  int iterations = 0;
  double residual = 0.0;        ///< relative residual reached
  double max_move = 0.0;        ///< largest displacement of a vertex
  /// The largest |x_v - centroid of its neighbours| after the solve,
  /// relative to the mesh size: how far from a fixed point of step v2.
  double fixed_point_error = 0.0;
  bool converged = false;
};

/// Relaxes the free vertices (fixed[v] == 0) in place. A free vertex with no
/// path to a fixed one has no defined harmonic position: std::invalid_argument.
RelaxationReport relax_to_centroids(TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& fixed,
                                    const RelaxationOptions& options = {});

}  // namespace vsdm
