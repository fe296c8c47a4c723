#pragma once
// The built-in brain-like phantom: a labelled implicit function meshed with
// CGAL Mesh_3 (image_mesher.h), so that the main job runs on any machine
// without data.
//
// The outer surface is a radial function over an ellipsoid (140 x 170 x
// 112 mm, flattened below), folded by a sum of seeded plane waves on the
// sphere (gyri and sulci) and cut by an interhemispheric fissure on top:
// non-convex, but star-shaped around the centre, hence always one genus-0
// surface. Inside, two putamen-like ellipsoids (about 12 x 28 x 18 mm)
// lie well away from it. Labels follow vsdm mesh-image's convention with
// FreeSurfer's putamen labels: bulk 1, left putamen (x < 0) 12, right 51.

#include <array>
#include <cstdint>
#include <vector>

#include "io/organ/image_mesher.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

inline constexpr std::int32_t kPhantomBulk = 1;
inline constexpr std::int32_t kPhantomLeftPutamen = 12;
inline constexpr std::int32_t kPhantomRightPutamen = 51;

struct PhantomShape {
  std::array<double, 3> semi_axes{68, 84, 56};  ///< x (left-right), y (back-front), z (up), mm
  double bottom_axis = 44;                       ///< z semi-axis below the centre (a flatter base)
  struct Wave {
    Point3 direction;  ///< unit vector
    double frequency = 0, phase = 0, amplitude = 0;
  };
  std::vector<Wave> folds;      ///< relative radial displacement: sum of amplitude * sin(...)
  double fissure_depth = 0.2;   ///< relative depth of the interhemispheric fissure
  double fissure_width = 0.1;   ///< its half width, in the x component of the direction
  struct Ellipsoid {
    Point3 centre;
    std::array<double, 3> semi_axes;
    double yaw = 0;  ///< rotation about z, radians
    std::int32_t label = 0;
  };
  std::array<Ellipsoid, 2> putamina;
};

/// The shape for a seed (deterministic on every platform: the numbers come
/// from splitmix64, not from <random> distributions).
PhantomShape make_phantom_shape(std::uint64_t seed);

/// The label at p (mm): a putamen label, kPhantomBulk, or 0 outside.
std::int32_t phantom_label(const PhantomShape& shape, const Point3& p);

/// The bounding box {min, max} of the shape, with a margin.
std::array<Point3, 2> phantom_box(const PhantomShape& shape);

struct PhantomOptions {
  std::size_t target_tets = 5000;  ///< approximate number of tets (the size of the mesh)
  std::uint64_t seed = 1;
  /// Cell and facet size in mm; 0: derived from target_tets.
  double cell_size = 0;
};

struct PhantomInfo {
  MeshingCriteria criteria;
  MesherStats stats;
};

/// Meshes the phantom. Throws std::runtime_error if a label is missing from
/// the mesh (it never should be: the triangulation is seeded from the
/// putamina).
TetMesh make_phantom(const PhantomOptions& options, PhantomInfo* info = nullptr);

/// The cell size (mm) that gives about target_tets tets (measured, in
/// [0.8, 30]).
double phantom_cell_size(std::size_t target_tets);

}  // namespace vsdm
