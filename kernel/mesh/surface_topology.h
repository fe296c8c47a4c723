#pragma once
// Combinatorial facts of a triangle surface (the outer surface of a tet mesh,
// or the surface of an internal structure): connected components, Euler
// characteristic, genus, boundary and non-manifold edges, non-manifold
// vertices, orientation consistency. Mapping to a ball needs one closed,
// manifold, consistently oriented component of Euler characteristic 2.

#include <cstdint>
#include <vector>

#include "kernel/mesh/topology.h"

namespace vsdm {

struct SurfaceComponent {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::int64_t euler = 0;          ///< V - E + F
  bool closed = false;             ///< no boundary edge
  bool manifold = false;           ///< no non-manifold edge or vertex
  bool oriented = false;           ///< every shared edge traversed both ways
  /// (2 - euler) / 2 for a closed, manifold, oriented component; -1 otherwise.
  std::int64_t genus = -1;
  std::int32_t first_face = -1;    ///< smallest triangle index of the component
  bool is_sphere() const { return closed && manifold && oriented && euler == 2; }
};

struct SurfaceTopology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t boundary_edges = 0;       ///< edges in one triangle
  std::size_t nonmanifold_edges = 0;    ///< edges in three or more triangles
  std::size_t nonmanifold_vertices = 0; ///< triangles around it form 2+ fans
  std::size_t misoriented_edges = 0;    ///< shared edges traversed the same way twice
  std::vector<SurfaceComponent> components;  ///< by first_face
  std::vector<std::int32_t> component_of_face;
  std::int64_t euler() const {
    return static_cast<std::int64_t>(vertices) - static_cast<std::int64_t>(edges) +
           static_cast<std::int64_t>(faces);
  }
  /// One component that is a closed, manifold, oriented sphere.
  bool is_sphere() const { return components.size() == 1 && components[0].is_sphere(); }
};

/// Analyses a triangle list (vertex ids of any numbering, non-negative;
/// std::invalid_argument for a negative id). Components are connected
/// through shared vertices, so surfaces pinched at a vertex form one
/// non-manifold component.
SurfaceTopology analyze_surface(const std::vector<Triangle>& triangles);

}  // namespace vsdm
