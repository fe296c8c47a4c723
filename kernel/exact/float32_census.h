#pragma once
// What a float32 export of a mesh would hold, and whether it still
// certifies: every coordinate rounded to the nearest float32 (ties to even,
// as a float writer does), then the exact census of the rounded mesh
// (kernel/exact/census.h). VTK and VTU files are often float32 (ParaView's
// default for points), and a certificate of the binary64 mesh says nothing
// about them (docs/quality.md).

#include <cstdint>

#include "kernel/exact/census.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct Float32Census {
  /// Coordinates beyond float32's range (they round to an infinity): then
  /// the census is not run and the float32 mesh does not certify.
  std::size_t overflow = 0;
  /// Non-zero coordinates that round to a float32 subnormal or to zero
  /// (relative error above 2^-24; information: the census is exact anyway).
  std::size_t subnormal = 0;
  /// Coordinates that change when rounded.
  std::size_t changed = 0;
  bool census_ran = false;
  Census census;  ///< exact, of the rounded mesh
  bool certified() const { return census_ran && census.all_positive(); }
};

/// The mesh with every coordinate rounded to the nearest float32 (as
/// binary64 values, exactly representable). Infinite where it overflows.
TetMesh round_to_float32(const TetMesh& mesh);

/// Rounds and runs the exact census (indices must be valid, coordinates
/// finite: std::invalid_argument otherwise).
Float32Census float32_census(const TetMesh& mesh);

}  // namespace vsdm
