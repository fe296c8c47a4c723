#pragma once
// The principal axes of a triangle surface: the eigenvectors of the
// covariance of its points weighted by area (each vertex carries a third of
// the area of its triangles), ordered by decreasing half extent (the largest
// |(p - centre) . axis| over the vertices), right-handed. Used to place a
// model in its target before step m1 and as a mesh target's frame.

#include <optional>
#include <vector>

#include "kernel/mesh/topology.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

/// centre: the frame's centre (default: the area-weighted centroid).
TargetSurface::Frame principal_axes(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                    std::optional<Point3> centre = std::nullopt);

}  // namespace vsdm
