#include "io/organ/organ_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "kernel/exact/census.h"

namespace vsdm {

OrganModel build_organ_model(const LabelImage& image, const OrganModelOptions& opt, const std::string& name,
                             const ProgressFn& progress) {
  const auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  OrganModel m;
  say("repairs");
  m.prepared = prepare_organ_image(image, opt.spec, opt.repair, name);
  for (const RepairStep& s : m.prepared.steps) say("  " + s.message);
  for (const std::string& w : m.prepared.warnings) say("  warning: " + w);

  const double hmax = std::max({image.spacing[0], image.spacing[1], image.spacing[2]});
  // Default: three voxels, rounded to 0.1 mm (1.33333 mm voxels give 4 mm).
  const double size = opt.size > 0 ? opt.size : std::max(std::round(30 * hmax) / 10, 3 * hmax / 2);
  m.criteria.facet_size = size;
  m.criteria.cell_size = size;
  m.criteria.facet_distance = opt.facet_distance > 0 ? opt.facet_distance : size / 4;
  MesherOptions mo;
  mo.criteria = m.criteria;
  mo.seed = opt.seed;
  mo.max_vertices = opt.max_vertices;
  // Refining until the surface complex is a manifold removes the pinched
  // vertices and edges that a coarse size leaves (seen on the putamina of
  // brain_seg at 3 mm); it cannot end where surfaces meet along a curve.
  m.manifold = true;
  for (const StructureContacts& c : m.prepared.contacts)
    if (c.touching_outside || !c.touching.empty()) m.manifold = false;
  mo.manifold = m.manifold;
  if (opt.inner_size > 0)
    for (std::int32_t l : m.prepared.structure_labels) mo.label_sizes.emplace_back(l, opt.inner_size);
  {
    char buf[160];
    std::snprintf(buf, sizeof buf, "meshing %lld x %lld x %lld voxels, size %g mm, facet distance %g mm",
                  static_cast<long long>(m.prepared.image.nx), static_cast<long long>(m.prepared.image.ny),
                  static_cast<long long>(m.prepared.image.nz), size, m.criteria.facet_distance);
    say(buf);
  }
  m.mesh = mesh_label_image(m.prepared.image, mo, &m.stats);
  if (m.stats.vertex_limit_reached)
    throw OrganDataError("Mesh_3 stopped at the vertex limit (" + std::to_string(opt.max_vertices) +
                         "): raise --max-vertices or use a larger --size");

  // Every requested label must be in the mesh: Mesh_3 can lose a small
  // subdomain that the mesh size cannot resolve.
  const auto has = [&](std::int32_t l) {
    return std::find(m.mesh.labels.begin(), m.mesh.labels.end(), l) != m.mesh.labels.end();
  };
  for (std::size_t s = 0; s < m.prepared.structure_labels.size(); ++s) {
    const std::int32_t l = m.prepared.structure_labels[s];
    if (!has(l)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, " voxels) is missing from the mesh at --size %g: it is too small for that "
                    "size; try --size %g", size, size / 2);
      throw OrganDataError("structure " + std::to_string(l) + " (" + std::to_string(m.prepared.input_voxels[s]) +
                           buf);
    }
  }
  if (!has(opt.spec.bulk_label))
    throw OrganDataError("the bulk (label " + std::to_string(opt.spec.bulk_label) +
                         ") is missing from the mesh: the internal structures fill the organ");

  // Into world millimetres. A mirror (determinant < 0) reverses every tet's
  // orientation: swapping two vertices keeps each tet positive. The census
  // then checks the rounding of the transform left every tet positive.
  if (!world_is_grid(image)) {
    say("to world coordinates: the image's voxel-to-world affine");
    for (Point3& p : m.mesh.points) p = grid_to_world(image, p);
    m.world.applied = true;
    m.world.determinant = affine_determinant(image.affine);
    if (m.world.determinant < 0) {
      for (Tet& t : m.mesh.tets) std::swap(t[2], t[3]);
      m.world.reoriented = true;
    }
    const Census c = exact_census(m.mesh);
    if (!c.all_positive())
      throw OrganDataError("the image's affine made " + std::to_string(c.negative + c.zero) +
                           " tets non-positive in world coordinates (rounding of nearly flat tets); try another --seed "
                           "or --size");
  }
  return m;
}

}  // namespace vsdm
