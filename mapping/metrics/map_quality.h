#pragma once
// The quality report of a mesh and of a map (issue 13, docs/quality.md):
// per-tet mean ratio and inversion margin, whether the float32-rounded mesh
// still certifies, and for a map the volume-share ratio of every tet and the
// area-share and angle ratios of every surface triangle against the model.
// The floors are the "usable" criteria; meeting them is reported,
// separately from the certificate (which is about signs only).

#include <cstdint>
#include <string>
#include <vector>

#include "kernel/exact/float32_census.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"
#include "mapping/metrics/distribution.h"

namespace vsdm {

/// A mesh by itself (vsdm check --quality, and the mapped mesh of a map).
struct MeshQuality {
  std::vector<double> mean_ratio;  ///< per tet, signed (mapping/metrics/tet_quality.h)
  std::vector<double> margin;      ///< per tet, kernel/exact/inversion_margin.h
  Distribution mean_ratio_summary;
  Distribution margin_summary;
  /// Tets whose margin is below 2^-24: the bound does not rule out a flip
  /// under float32 rounding (the census of the rounded mesh decides).
  std::size_t below_float32_margin = 0;
  Float32Census float32;           ///< exact census of the float32-rounded mesh
};

/// worst: how many of the worst tets each summary lists. threads: the
/// figures are computed as independent jobs on that many threads (0: every
/// core), with the same result for any number.
MeshQuality mesh_quality(const TetMesh& mesh, std::size_t worst = 10, unsigned threads = 1);

/// One surface of a map: the OMS, or an IMS.
struct SurfaceInput {
  std::string name;                 ///< "OMS", "IMS 1 (labels 12)"
  std::vector<Triangle> triangles;  ///< global vertex ids
};

struct SurfaceQuality {
  std::string name;
  std::vector<double> area_share;   ///< per triangle
  std::vector<double> angle;        ///< per triangle: min corner angle ratio
  Distribution area_share_summary, angle_summary;
};

/// The usable-map floors of issue 13.
struct QualityFloors {
  double volume_share = 0.01;       ///< every tet's volume share at least this share of the model's
  double area_share = 0.01;         ///< every surface triangle's area share likewise
  double mean_ratio_of_model = 0.1; ///< the worst mean ratio at least this times the model's worst
};

struct MapQuality {
  MeshQuality mapped;
  Distribution model_mean_ratio;    ///< of the model (its worst is the reference)
  std::vector<double> volume_share; ///< per tet
  Distribution volume_share_summary;
  std::vector<SurfaceQuality> surfaces;
  QualityFloors floors;
  bool volume_share_ok = false;     ///< min volume share >= floors.volume_share
  bool area_share_ok = false;       ///< every surface's min area share >= floors.area_share
  bool mean_ratio_ok = false;       ///< min mean ratio >= floors.mean_ratio_of_model x the model's min
  bool float32_ok = false;          ///< the float32-rounded map certifies (exact census)
  bool usable() const { return volume_share_ok && area_share_ok && mean_ratio_ok && float32_ok; }
  /// One line per floor: met or not, with the figures.
  std::vector<std::string> floor_lines() const;
};

/// model and mapped must have the same tets (std::invalid_argument).
/// threads as for mesh_quality.
MapQuality map_quality(const TetMesh& model, const TetMesh& mapped, const std::vector<SurfaceInput>& surfaces,
                       const QualityFloors& floors = {}, std::size_t worst = 10, unsigned threads = 1);

}  // namespace vsdm
