#pragma once
// The quality figures of a mesh or a map as terminal text and JSON, shared
// by vsdm check --quality and vsdm map (docs/quality.md).

#include <string>

#include "io/json/json_writer.h"
#include "mapping/metrics/map_quality.h"

namespace vsdm::cli {

/// The "distribution" object: count, min, min_id, max, mean, percentiles,
/// below (threshold, count), histogram (edges, counts), worst (id, value).
void write_distribution_json(JsonWriter& j, const Distribution& d);
/// The "quality" object of a mesh: mean_ratio, inversion_margin,
/// below_float32_margin, float32 (rounded census).
void write_mesh_quality_json(JsonWriter& j, const MeshQuality& q, std::size_t max_ids);
/// The "quality" object of a map: the mesh's, plus model_mean_ratio,
/// volume_share_ratio, surfaces, floors and usable.
void write_map_quality_json(JsonWriter& j, const MapQuality& q, std::size_t max_ids);

/// Terminal lines (two-space indent).
std::string mesh_quality_text(const MeshQuality& q, std::size_t max_ids);
std::string map_quality_text(const MapQuality& q, std::size_t max_ids);
/// The line that says what a float32 export of the mesh would hold.
std::string float32_text(const Float32Census& f);

}  // namespace vsdm::cli
