#pragma once
// Target descriptions on the command line's files: the sphere / ellipsoid
// objects of map-surface and map, and the target volume of `vsdm map`
// (docs/cli.md, "vsdm map"):
//
//   {"outer": {"type": "sphere", "center": [x, y, z], "radius": r}
//             or {"type": "ellipsoid", "center": [...], "axes": [a, b, c],
//                 "rotation": [[...], [...], [...]]},
//    "inner": [{"label": 12, "shape": "auto"},
//              {"labels": [4, 43], "shape": {"type": "ellipsoid", ...}}, ...]}
//
// or a labelled target tet mesh (the paper's form): its boundary is the
// outer target, each label other than the one at the boundary an inner
// target receiving the model structure of the same label; each surface is
// fitted by a sphere or an ellipsoid and refused when it is not one.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/json/json_reader.h"
#include "mapping/target/inner_target.h"
#include "mapping/pipeline/vsdm_pipeline.h"

namespace vsdm::cli {

/// A sphere or ellipsoid object {"type": ..., "center": ..., ...}; other
/// types: ParseError naming the allowed ones (`allowed` for the message).
/// rotation (when given) is R of the surface-mapping convention: the points
/// are c + R y, so R's columns are the axes' directions.
struct Quadric {
  bool sphere = true;
  EllipsoidPose pose;
};
Quadric parse_quadric(const JsonValue& object, const std::string& source);

/// A target volume, from JSON or a labelled tet mesh (by extension). Every
/// file read goes into files (path, SHA-256); notes says how a mesh was
/// fitted. ParseError for unreadable or wrong input (file, line, what).
VolumeTargetSpec read_volume_target(const std::string& path, std::vector<std::pair<std::string, std::string>>& files,
                                    std::vector<std::string>& notes);

/// Three numbers [x, y, z] (ParseError naming `what` otherwise).
Point3 json_point(const JsonValue& v, std::string_view what, const std::string& source);

/// The JSON form of a target volume, from its text (read_volume_target's
/// parser; fuzzed by fuzz/fuzz_target_volume.cpp). ParseError for anything
/// but a well-formed target: positive finite axes, an orthonormal rotation
/// with determinant +1, labels in one inner target at most.
VolumeTargetSpec parse_volume_target(std::string_view text, const std::string& source);

/// A one-line description of a quadric.
std::string describe(const Quadric& q);

}  // namespace vsdm::cli
