// vsdm mesh-image and vsdm phantom, run as a user runs them: exit codes,
// messages, reports, determinism across processes, the bad-input catalogue.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/label_images.h"

#include "io/common/file_util.h"
#include "io/common/zlib_stream.h"
#include "io/image/image_io.h"
#include "io/image/label_image.h"
#include "io/mesh/mesh_io.h"
#include "tests/io/image/fixture_images.h"
#include "tests/support/run_vsdm.h"
#include "tests/support/temp_dir.h"

using vsdm::test::Run;
using vsdm::test::TempDir;
using vsdm::test::run;

using vsdm::test::ball_image;
using vsdm::test::paint_ball;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A ball of `label` (radius r voxels) in an n^3 image, 1 mm voxels.
void paint(vsdm::LabelImage& img, double cx, double cy, double cz, double r, std::int32_t label) {
  for (std::int64_t k = 0; k < img.nz; ++k)
    for (std::int64_t j = 0; j < img.ny; ++j)
      for (std::int64_t i = 0; i < img.nx; ++i)
        if ((i - cx) * (i - cx) + (j - cy) * (j - cy) + (k - cz) * (k - cz) <= r * r)
          img.labels[img.index(i, j, k)] = label;
}

}  // namespace

TEST_CASE("vsdm phantom: mappable, certified by vsdm check, the same bytes in every process", "[cli][phantom]") {
  TempDir dir;
  const Run r = run("phantom " + dir / "a.mesh" + " --report " + dir / "a.json");
  CHECK(r.status == 0);
  CHECK(contains(r.output, "  verdict    MAPPABLE: "));
  CHECK(contains(r.output, "structures 12, 51 genus 0 and strictly inside"));
  const std::string json = vsdm::read_file(dir / "a.json");
  CHECK(contains(json, "\"mappable_to_ball\": true"));
  CHECK(contains(json, "\"exit_code\": 0"));
  CHECK(contains(json, "\"right_putamen\": 51"));
  const Run c = run("check " + dir / "a.mesh" + " --inner 12 --inner 51 --require-ball");
  CHECK(c.status == 0);
  CHECK(contains(c.output, "CERTIFIED: all"));
  CHECK(run("phantom " + dir / "b.mesh --quiet").status == 0);
  CHECK(vsdm::read_file(dir / "a.mesh") == vsdm::read_file(dir / "b.mesh"));
  CHECK(run("phantom " + dir / "c.mesh --seed 7 --quiet").status == 0);
  CHECK(vsdm::read_file(dir / "a.mesh") != vsdm::read_file(dir / "c.mesh"));
  const Run bad = run("phantom " + dir / "d.mesh --size 10");
  CHECK(bad.status == 2);
  CHECK(contains(bad.output, "--size expects an integer in [2000, 5000000], found '10'"));
}

TEST_CASE("vsdm mesh-image: repairs, reports, and the same mesh in every process", "[cli][mesh-image]") {
  TempDir dir;
  vsdm::LabelImage img = ball_image(34, 13, 3);
  paint(img, 16.5, 16.5, 16.5, 3, 0);   // a cavity
  paint(img, 22, 16.5, 16.5, 3, 12);    // an inner structure
  img.labels[img.index(1, 1, 1)] = 3;   // a stray voxel
  vsdm::write_label_image(dir / "organ.inr.gz", img);
  const std::string args = "mesh-image " + dir / "organ.inr.gz" + " ";
  const Run r = run(args + dir / "a.mesh --inner 12 --size 4 --report " + dir / "a.json");
  CHECK(r.status == 0);
  CHECK(contains(r.output, "repair     organ: kept the largest of 2 components"));
  CHECK(contains(r.output, "repair     organ: filled 1 cavity"));
  CHECK(contains(r.output, "  verdict    MAPPABLE: "));
  CHECK(contains(r.output, "vsdm mesh-image: ["));  // progress lines on stderr
  const std::string json = vsdm::read_file(dir / "a.json");
  CHECK(contains(json, "\"action\": \"largest_component\""));
  CHECK(contains(json, "\"voxels_removed\": 1"));
  CHECK(contains(json, "\"action\": \"fill_cavities\""));
  CHECK(contains(json, "\"mappable_to_ball\": true"));
  CHECK(contains(json, "\"manifold\": true"));
  CHECK(run("check " + dir / "a.mesh --inner 12 --require-ball").status == 0);
  CHECK(run(args + dir / "b.mesh --inner 12 --size 4 --quiet").status == 0);
  CHECK(vsdm::read_file(dir / "a.mesh") == vsdm::read_file(dir / "b.mesh"));
  // Another format, another bulk label.
  const Run v = run(args + dir / "c.vtk --inner 12 --size 4 --bulk-label 7 --quiet");
  CHECK(v.status == 0);
  CHECK(run("check " + dir / "c.vtk --inner 12 --require-ball").status == 0);
}

TEST_CASE("vsdm mesh-image: a structure touching the outside is reported, --detach-inner fixes it",
          "[cli][mesh-image]") {
  TempDir dir;
  vsdm::LabelImage img = ball_image(30, 11, 3);
  paint(img, 14.5 + 9, 14.5, 14.5, 4, 7);
  vsdm::write_label_image(dir / "t.inr", img);
  const Run r = run("mesh-image " + dir / "t.inr " + dir / "t.mesh --inner 7 --size 3");
  CHECK(r.status == 3);
  CHECK(contains(r.output, "warning    structure 7 touches the outside of the organ at "));
  CHECK(contains(r.output, "WRITTEN, NOT MAPPABLE to a ball: structure 7 touches the outer surface"));
  CHECK(std::filesystem::exists(dir / "t.mesh"));
  const Run d = run("mesh-image " + dir / "t.inr " + dir / "d.mesh --inner 7 --size 3 --detach-inner");
  CHECK(d.status == 0);
  CHECK(contains(d.output, "repair     structure 7: moved "));
}

TEST_CASE("vsdm mesh-image: the bad-input catalogue, exit codes and messages, nothing written", "[cli][mesh-image]") {
  TempDir dir;
  vsdm::write_label_image(dir / "ok.inr", ball_image(16, 5, 3));
  const std::string good = vsdm::read_file(dir / "ok.inr");
  vsdm::write_file_atomic(dir / "truncated.inr", good.substr(0, good.size() - 10));
  std::string wrong = good;
  wrong.replace(wrong.find("TYPE=unsigned fixed"), 19, "TYPE=complex       ");
  vsdm::write_file_atomic(dir / "wrong_type.inr", wrong);
  const std::string gz = vsdm::gzip(good);
  vsdm::write_file_atomic(dir / "truncated.inr.gz", gz.substr(0, gz.size() / 2));
  vsdm::write_file_atomic(dir / "not_inr.inr", "P5\n16 16\n255\n");

  struct Bad {
    std::string args;
    int status;
    std::string message;
  };
  const std::string out = dir / "out.mesh";
  const Bad cases[] = {
      {dir / "missing.inr " + out, 4,
       "NOT WRITTEN: the image cannot be read: " + dir / "missing.inr: cannot open: No such file or directory"},
      {dir / "wrong_type.inr " + out, 4,
       dir / "wrong_type.inr:6: expected TYPE=unsigned fixed, signed fixed or float, found 'complex'"},
      {dir / "truncated.inr " + out, 4,
       dir / "truncated.inr: expected 4096 bytes of voxel data after the 256-byte header (16 x 16 x 16 voxels of 8 "
             "bits), found 4086 (truncated?)"},
      {dir / "truncated.inr.gz " + out, 4, "expected more gzip data, found end of file (truncated .gz)"},
      {dir / "not_inr.inr " + out, 4, "not_inr.inr: expected a label image: INR ('#INRIMAGE-4#{'), NIfTI-1 or NIfTI-2"},
      {dir / "ok.inr " + out + " --inner 99", 2,
       "--inner 99: label 99 has no voxel in " + dir / "ok.inr (labels present: 0 ("},
      {dir / "ok.inr " + out + " --organ 4", 2, "--organ 4: label 4 has no voxel in "},
      {dir / "ok.inr " + out + " --inner 3 --bulk-label 3", 2,
       "--bulk-label 3 collides with --inner 3 (an internal structure keeps its first image label, 3); choose another "
       "--bulk-label"},
      {dir / "ok.inr " + dir / "out.obj", 2, "unknown mesh format '.obj': expected one of .mesh"},
      {dir / "ok.inr " + dir / "ok.inr", 2, "the output would overwrite the input"},
      {dir / "ok.inr", 2, "mesh-image takes an image (.inr, .nii, .hdr/.img, .mgh, .mgz; .gz too) and an output mesh"},
      {dir / "ok.inr " + out + " --size 0", 2, "--size expects a number in"},
  };
  for (const Bad& b : cases) {
    const Run r = run("mesh-image " + b.args + " --report " + dir / "report.json");
    INFO(b.args << "\n" << r.output);
    CHECK(r.status == b.status);
    CHECK(contains(r.output, b.message));
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // An unreadable image still gives a report that says why.
  run("mesh-image " + dir / "wrong_type.inr " + out + " --report " + dir / "why.json");
  const std::string json = vsdm::read_file(dir / "why.json");
  CHECK(contains(json, "\"error\": \"" + dir / "wrong_type.inr:6: expected TYPE="));
  CHECK(contains(json, "\"exit_code\": 4"));
}

namespace {

// The world point of a grid-frame point p by the affine nibabel reads in the
// fixture (its .expected): world = A (p / spacing) + t, written here apart
// from the tool's own code.
vsdm::Point3 by_affine(const vsdm::LabelImage& nibabel, const std::array<double, 3>& spacing, const vsdm::Point3& p) {
  vsdm::Point3 w;
  for (std::size_t r = 0; r < 3; ++r) {
    w[r] = nibabel.affine[r][3];
    for (std::size_t c = 0; c < 3; ++c) w[r] += nibabel.affine[r][c] * (p[c] / spacing[c]);
  }
  return w;
}

}  // namespace

TEST_CASE("vsdm mesh-image: NIfTI in world millimetres as the affine says, mirrors reoriented", "[cli][mesh-image]") {
  TempDir dir;
  for (const char* name : {"ball_oblique.nii.gz", "ball_flipped.nii.gz"}) {
    INFO(name);
    const std::string nii = vsdm::test::image_fixture_path(name);
    const vsdm::LabelImage nibabel = vsdm::test::expected_fixture_image(name);
    // The same labels as an INR image in the NIfTI's grid frame (spacing =
    // the affine's column lengths, origin 0): Mesh_3 makes the same mesh.
    const vsdm::LabelImage read = vsdm::read_image(nii);
    vsdm::LabelImage grid = vsdm::make_label_image(read.nx, read.ny, read.nz, read.spacing, {0, 0, 0});
    grid.labels = read.labels;
    CHECK(grid.labels == nibabel.labels);
    vsdm::write_label_image(dir / "grid.inr", grid);

    const Run w = run("mesh-image " + nii + " " + dir / "world.mesh --inner 2 --chords none --report " + dir / "w.json");
    const Run g = run("mesh-image " + dir / "grid.inr " + dir / "grid.mesh --inner 2 --chords none --quiet");
    REQUIRE(w.status == 0);
    REQUIRE(g.status == 0);
    CHECK(w.output.find('\r') == std::string::npos);  // plain progress lines: not a terminal
    const bool mirror = std::string(name) == "ball_flipped.nii.gz";
    CHECK(contains(w.output, mirror ? "  affine     qform (code 1, scanner, qfac -1): voxel -> world mm [["
                                    : "  affine     sform (code 2, aligned): voxel -> world mm [["));
    CHECK(contains(w.output, mirror ? "a mirror: vertices 2 and 3 of every tet swapped to keep it positive"
                                    : "carried into world mm by the affine (determinant 1.287)"));
    const std::string json = vsdm::read_file(dir / "w.json");
    CHECK(contains(json, "\"format\": \"NIfTI-1\""));
    CHECK(contains(json, std::string("\"reoriented\": ") + (mirror ? "true" : "false")));
    CHECK(contains(json, "\"affine_source\": \"" + std::string(mirror ? "qform" : "sform")));

    const vsdm::TetMesh wm = vsdm::read_mesh(dir / "world.mesh");
    const vsdm::TetMesh gm = vsdm::read_mesh(dir / "grid.mesh");
    REQUIRE(wm.points.size() == gm.points.size());
    REQUIRE(wm.tets.size() == gm.tets.size());
    double worst = 0;
    for (std::size_t i = 0; i < gm.points.size(); ++i) {
      const vsdm::Point3 want = by_affine(nibabel, read.spacing, gm.points[i]);
      for (std::size_t k = 0; k < 3; ++k) worst = std::max(worst, std::abs(wm.points[i][k] - want[k]));
    }
    // sform: the affine is the file's, bit for bit; qform: nibabel computes
    // it in float32.
    CHECK(worst <= (mirror ? 1e-4 : 1e-12));
    for (std::size_t t = 0; t < gm.tets.size(); ++t) {
      const vsdm::Tet& a = gm.tets[t];
      CHECK(wm.tets[t] == (mirror ? vsdm::Tet{a[0], a[1], a[3], a[2]} : a));
    }
    CHECK(wm.labels == gm.labels);
  }
}

TEST_CASE("vsdm mesh-image: bad NIfTI, MGH and Analyze input, nothing written", "[cli][mesh-image]") {
  TempDir dir;
  const std::string gz = vsdm::test::image_fixture_bytes("ball_oblique.nii.gz");
  vsdm::write_file_atomic(dir / "cut.nii.gz", gz.substr(0, gz.size() / 2));
  std::string nii = vsdm::test::image_fixture_bytes("nifti1_qform_flipped.nii");
  nii[0] = 0x5d;  // sizeof_hdr 349
  vsdm::write_file_atomic(dir / "size.nii", nii);
  vsdm::write_file_atomic(dir / "lonely.hdr", vsdm::test::image_fixture_bytes("analyze.hdr"));
  const std::string out = dir / "out.mesh";
  const struct {
    std::string image;
    std::string message;
  } cases[] = {
      {dir / "cut.nii.gz", "expected more gzip data, found end of file (truncated .gz)"},
      {dir / "size.nii", "expected a NIfTI-1 or Analyze 7.5 header (sizeof_hdr 348) or a NIfTI-2 header (540), found sizeof_hdr 349"},
      {vsdm::test::image_fixture_path("nifti1_fraction.nii"), "holds 0.5: a label image needs whole-number labels"},
      {dir / "lonely.hdr", "expected the .img file of this .hdr"},
  };
  for (const auto& c : cases) {
    const Run r = run("mesh-image " + c.image + " " + out);
    INFO(r.output);
    CHECK(r.status == 4);
    CHECK(contains(r.output, "NOT WRITTEN: the image cannot be read: "));
    CHECK(contains(r.output, c.message));
    CHECK_FALSE(std::filesystem::exists(out));
  }
}
