#include "mapping/volume/relaxation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <stdexcept>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

#include "kernel/mesh/union_find.h"
#include "kernel/parallel/thread_pool.h"

namespace vsdm {
namespace {

// The neighbours of every vertex (the vertices of its link), compressed:
// each chunk of vertices gathers its rows on the pool, the rows are joined
// in vertex order.
void neighbours(const TetMesh& mesh, const MeshTopology& topo, ThreadPool& pool, std::vector<std::int64_t>& off,
                std::vector<std::int32_t>& nb) {
  const std::size_t nv = mesh.points.size(), grain = 4096;
  std::vector<std::vector<std::int32_t>> rows(ThreadPool::chunk_count(nv, grain));
  off.assign(nv + 1, 0);
  pool.for_chunks(nv, grain, [&](std::size_t begin, std::size_t end) {
    std::vector<std::int32_t>& out = rows[begin / grain];
    std::vector<std::int32_t> scratch;
    for (std::size_t v = begin; v < end; ++v) {
      scratch.clear();
      for (std::int32_t t : topo.one_ball(static_cast<std::int32_t>(v)))
        for (std::int32_t w : mesh.tets[t])
          if (w != static_cast<std::int32_t>(v)) scratch.push_back(w);
      std::sort(scratch.begin(), scratch.end());
      scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
      out.insert(out.end(), scratch.begin(), scratch.end());
      off[v + 1] = static_cast<std::int64_t>(scratch.size());
    }
  });
  for (std::size_t v = 0; v < nv; ++v) off[v + 1] += off[v];
  nb.clear();
  nb.reserve(static_cast<std::size_t>(off[nv]));
  for (const std::vector<std::int32_t>& r : rows) nb.insert(nb.end(), r.begin(), r.end());
}

// Preconditioned conjugate gradient on A x = b from the guess in x, the
// loop of Eigen's ConjugateGradient written out so that the three
// coordinates can share one preconditioner (its solve is const) and run
// concurrently. Stops at |r| <= tolerance |b|; returns the iterations and
// the relative residual reached.
template <class Matrix, class Preconditioner>
std::pair<int, double> conjugate_gradient(const Matrix& A, const Preconditioner& pre, const Eigen::VectorXd& b,
                                          Eigen::VectorXd& x, double tolerance, int max_iterations) {
  const double b2 = b.squaredNorm();
  if (b2 == 0) {
    x.setZero();
    return {0, 0.0};
  }
  Eigen::VectorXd r = b - A * x;
  const double threshold = std::max(tolerance * tolerance * b2, std::numeric_limits<double>::min());
  double r2 = r.squaredNorm();
  if (r2 < threshold) return {0, std::sqrt(r2 / b2)};
  Eigen::VectorXd p = pre.solve(r), z(b.size()), q(b.size());
  double rz = r.dot(p);
  int i = 0;
  while (i < max_iterations) {
    q.noalias() = A * p;
    const double alpha = rz / p.dot(q);
    x += alpha * p;
    r -= alpha * q;
    r2 = r.squaredNorm();
    if (r2 < threshold) break;
    z = pre.solve(r);
    const double rz_old = rz;
    rz = r.dot(z);
    p = z + (rz / rz_old) * p;
    ++i;
  }
  return {i, std::sqrt(r2 / b2)};
}

}  // namespace

RelaxationReport relax_to_centroids(TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& fixed,
                                    const RelaxationOptions& opt) {
  const std::size_t nv = mesh.points.size();
  if (fixed.size() != nv) throw std::invalid_argument("relax_to_centroids: fixed must have one entry per vertex");
  ThreadPool pool(opt.threads);
  std::vector<std::int64_t> off;
  std::vector<std::int32_t> nb;
  neighbours(mesh, topo, pool, off, nb);

  // Unknowns: the free vertices that some tet uses.
  std::vector<std::int32_t> index(nv, -1);
  std::vector<std::int32_t> unknowns;
  for (std::size_t v = 0; v < nv; ++v)
    if (!fixed[v] && off[v + 1] > off[v]) {
      index[v] = static_cast<std::int32_t>(unknowns.size());
      unknowns.push_back(static_cast<std::int32_t>(v));
    }
  RelaxationReport rep;
  rep.free_vertices = unknowns.size();
  if (unknowns.empty()) {
    rep.converged = true;
    return rep;
  }
  // Every free component must touch a fixed vertex, or the system is singular.
  {
    UnionFind uf(nv);
    for (std::size_t v = 0; v < nv; ++v)
      for (std::int64_t i = off[v]; i < off[v + 1]; ++i) uf.unite(static_cast<std::int32_t>(v), nb[i]);
    std::vector<std::uint8_t> anchored(nv, 0);
    for (std::size_t v = 0; v < nv; ++v)
      if (fixed[v]) anchored[uf.find(static_cast<std::int32_t>(v))] = 1;
    for (std::int32_t v : unknowns)
      if (!anchored[uf.find(v)])
        throw std::invalid_argument("relax_to_centroids: vertex " + std::to_string(v) +
                                    " is in a component without a fixed vertex");
  }

  const auto n = static_cast<Eigen::Index>(unknowns.size());
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(n) * 16);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
  Eigen::MatrixXd x0(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::int32_t v = unknowns[static_cast<std::size_t>(i)];
    const double deg = static_cast<double>(off[v + 1] - off[v]);
    trip.emplace_back(i, i, deg);
    for (std::int64_t k = off[v]; k < off[v + 1]; ++k) {
      const std::int32_t w = nb[k];
      if (index[w] >= 0) trip.emplace_back(i, index[w], -1.0);
      else
        for (int c = 0; c < 3; ++c) rhs(i, c) += mesh.points[w][c];
    }
    for (int c = 0; c < 3; ++c) x0(i, c) = mesh.points[v][c];
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  trip = {};
  Eigen::IncompleteCholesky<double> pre;
  pre.compute(A);
  if (pre.info() != Eigen::Success) throw std::runtime_error("relax_to_centroids: the preconditioner failed");
  // A is symmetric: its transpose, row-major, gives the same products
  // with a dot product per row.
  const auto At = A.transpose();
  Eigen::MatrixXd x(n, 3);
  std::pair<int, double> solved[3];
  pool.for_chunks(3, 1, [&](std::size_t c, std::size_t) {
    Eigen::VectorXd xc = x0.col(static_cast<Eigen::Index>(c));
    solved[c] = conjugate_gradient(At, pre, rhs.col(static_cast<Eigen::Index>(c)), xc, opt.tolerance, opt.max_iterations);
    x.col(static_cast<Eigen::Index>(c)) = xc;
  });
  rep.converged = true;
  for (const auto& s : solved) {
    rep.iterations = std::max(rep.iterations, s.first);
    rep.residual = std::max(rep.residual, s.second);
    rep.converged &= s.second <= opt.tolerance;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::int32_t v = unknowns[static_cast<std::size_t>(i)];
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double nx = x(i, c);
      d2 += (nx - mesh.points[v][c]) * (nx - mesh.points[v][c]);
      mesh.points[v][c] = nx;
    }
    rep.max_move = std::max(rep.max_move, std::sqrt(d2));
  }
  // How far from step v2's fixed point, relative to the bounding box.
  Point3 lo = mesh.points[unknowns[0]], hi = lo;
  for (const Point3& p : mesh.points)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300});
  for (std::int32_t v : unknowns) {
    Point3 c{0, 0, 0};
    const double deg = static_cast<double>(off[v + 1] - off[v]);
    for (std::int64_t k = off[v]; k < off[v + 1]; ++k)
      for (int j = 0; j < 3; ++j) c[j] += mesh.points[nb[k]][j] / deg;
    const double e = std::sqrt((c[0] - mesh.points[v][0]) * (c[0] - mesh.points[v][0]) +
                               (c[1] - mesh.points[v][1]) * (c[1] - mesh.points[v][1]) +
                               (c[2] - mesh.points[v][2]) * (c[2] - mesh.points[v][2]));
    rep.fixed_point_error = std::max(rep.fixed_point_error, e / size);
  }
  return rep;
}

}  // namespace vsdm
