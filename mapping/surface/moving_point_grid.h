#pragma once
// A spatial index of points that move: a uniform grid of buckets over a
// box, each point in the bucket of its cell. Moving a point is O(1) (swap
// out of its old bucket, push into the new one), so the index stays exact
// and fast while step m1 moves vertices after every control point; the
// nearest-point query searches cubic shells of cells outwards from the
// query's cell and stops as soon as no unvisited cell can hold a closer
// point. Points outside the box go to its border cells, whose extent is
// treated as unbounded, so queries stay exact for any position.

#include <array>
#include <cstdint>
#include <vector>

#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

class MovingPointGrid {
 public:
  /// A grid over [lo, hi] with about cells_per_point * points.size() cells
  /// (at most 2^24), holding points with ids 0..size-1. Points must be
  /// finite (std::invalid_argument).
  MovingPointGrid(const Point3& lo, const Point3& hi, const std::vector<Point3>& points,
                  double cells_per_point = 2.0);

  /// Moves point id to p.
  void move(std::int32_t id, const Point3& p);
  const Point3& position(std::int32_t id) const { return pos_[id]; }
  std::size_t size() const { return pos_.size(); }

  /// The id of a point nearest to q (ties: the first found), -1 when empty.
  /// Exact with respect to the binary64 squared distances it compares.
  std::int32_t nearest(const Point3& q) const;

  /// Cells visited by the queries so far (a cost figure for reports).
  std::uint64_t cells_visited() const { return cells_visited_; }

 private:
  std::array<int, 3> cell_of(const Point3& p) const;
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n_[1] + static_cast<std::size_t>(j)) * n_[0] + static_cast<std::size_t>(i);
  }
  // Squared distance from q to cell (i, j, k), border cells unbounded outwards.
  double cell_distance2(const Point3& q, int i, int j, int k) const;

  Point3 lo_{};
  std::array<double, 3> h_{};      // cell sizes
  std::array<int, 3> n_{};         // cells per axis
  std::vector<std::vector<std::int32_t>> buckets_;
  std::vector<Point3> pos_;
  std::vector<std::uint32_t> cell_;  // bucket of each point
  std::vector<std::uint32_t> slot_;  // its place in the bucket
  mutable std::uint64_t cells_visited_ = 0;
};

}  // namespace vsdm
