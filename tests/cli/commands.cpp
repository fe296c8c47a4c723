// The vsdm executable, run as a user runs it: exit codes, reports, errors.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/run_vsdm.h"
#include "tests/support/temp_dir.h"

#include "tests/support/exact_oracle.h"
#include "io/common/file_util.h"
#include "io/mesh/mesh_io.h"
#include "io/common/sha256.h"
#include "kernel/repair/chords.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/topology.h"

namespace fs = std::filesystem;

using vsdm::test::Run;
using vsdm::test::TempDir;
using vsdm::test::run;

namespace {

// The integer value of "key": N in a JSON text (first occurrence).
long long json_int(const std::string& json, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\"\\s*:\\s*(-?[0-9]+)");
  REQUIRE(std::regex_search(json, m, re));
  return std::stoll(m[1]);
}

std::string json_raw(const std::string& json, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\"\\s*:\\s*(\\[[^\\]]*\\]|\"[^\"]*\"|true|false|null)");
  REQUIRE(std::regex_search(json, m, re));
  std::string s = m[1];
  s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == ' ' || c == '\n'; }), s.end());
  return s;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST_CASE("vsdm demo maps the phantom and certifies the map", "[cli]") {
  const Run r = run("demo");
  CHECK(r.status == 0);
  CHECK(r.output.find("demo passed") != std::string::npos);
  CHECK(r.output.find("Table 1") != std::string::npos);
  // The default phantom: 4,858 tets from Mesh_3, 6,060 after its chords
  // (the structures' and the outer boundary's) are split.
  CHECK(r.output.find("verdict    CERTIFIED: all 6060 tets") != std::string::npos);
}

TEST_CASE("check certifies a clean mesh and writes the JSON report", "[cli]") {
  TempDir d;
  REQUIRE(run("generate cube " + (d / "c.mesh") + " --n 4").status == 0);
  const Run r = run("check " + (d / "c.mesh") + " --json " + (d / "r.json"));
  CHECK(r.status == 0);
  CHECK(r.output.find("CERTIFIED: all 384 tets strictly positive") != std::string::npos);
  const std::string json = vsdm::read_file(d / "r.json");
  CHECK(json_int(json, "positive") == 384);
  CHECK(json_int(json, "zero") == 0);
  CHECK(json_int(json, "negative") == 0);
  CHECK(json_raw(json, "certified") == "true");
  CHECK(json_raw(json, "sha256") == "\"" + vsdm::sha256_hex(vsdm::read_file(d / "c.mesh")) + "\"");
  CHECK(json_raw(json, "mappable_to_ball") == "true");
  CHECK(json_int(json, "exit_code") == 0);
}

TEST_CASE("check reports inverted tets by id, exit 1, as the oracle says", "[cli]") {
  TempDir d;
  vsdm::CubeMeshOptions o;
  o.n = 5;
  o.jitter = 0.45;
  o.seed = 11;
  const vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  std::string want = "[";
  std::size_t negatives = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const vsdm::Tet& k = m.tets[t];
    if (vsdm::test::rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) ==
        vsdm::Sign::Negative)
      want += (negatives++ ? "," : "") + std::to_string(t);
  }
  want += "]";
  REQUIRE(negatives > 0);
  vsdm::write_mesh(d / "t.vtk", m);
  const Run r = run("check " + (d / "t.vtk") + " --max-ids 100000 --json " + (d / "r.json"));
  CHECK(r.status == 1);
  const std::string json = vsdm::read_file(d / "r.json");
  CHECK(json_int(json, "negative") == static_cast<long long>(negatives));
  CHECK(json_raw(json, "negative_ids") == want);
  CHECK(json_raw(json, "certified") == "false");
  CHECK(json_raw(json, "valid") == "true");
}

TEST_CASE("degenerate tets are not certified", "[cli]") {
  TempDir d;
  write(d / "flat.mesh",
        "MeshVersionFormatted 2\nDimension 3\nVertices\n5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 1 0 0\n"
        "Tetrahedra\n2\n1 2 3 4 1\n1 2 5 3 1\nEnd\n");
  const Run r = run("check " + (d / "flat.mesh") + " --json " + (d / "r.json"));
  CHECK(r.status == 1);
  const std::string json = vsdm::read_file(d / "r.json");
  CHECK(json_int(json, "zero") == 1);
  CHECK(json_raw(json, "zero_ids") == "[1]");
}

TEST_CASE("bad input: file:line messages and exit 4", "[cli]") {
  TempDir d;
  write(d / "bad.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 x 0\n");
  Run r = run("check " + (d / "bad.mesh"));
  CHECK(r.status == 4);
  CHECK(r.output.find("bad.mesh:5: expected z coordinate, found 'x'") != std::string::npos);
  r = run("check " + (d / "missing.mesh"));
  CHECK(r.status == 4);
  CHECK(r.output.find("missing.mesh: cannot open") != std::string::npos);
  r = run("check " + (d / "x.stl"));
  CHECK(r.status == 4);
  CHECK(r.output.find("unknown mesh format") != std::string::npos);
}

TEST_CASE("usage errors exit 2", "[cli]") {
  CHECK(run("").status == 2);
  CHECK(run("frobnicate").status == 2);
  CHECK(run("check").status == 2);
  CHECK(run("check a.mesh --bogus").status == 2);
  CHECK(run("check a.mesh --max-ids -3").status == 2);
  CHECK(run("generate cube x.mesh --n 0").status == 2);
  CHECK(run("help").status == 0);
  CHECK(run("--version").output.find("vsdm ") == 0);
}

TEST_CASE("an invalid mesh exits 3, --require-ball refuses obstacles", "[cli]") {
  TempDir d;
  // Two tets sharing only vertex 1: a non-manifold vertex.
  write(d / "pinch.mesh",
        "MeshVersionFormatted 2\nDimension 3\nVertices\n7\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
        "-1 0 0 0\n0 -1 0 0\n0 0 -1 0\nTetrahedra\n2\n1 2 3 4 1\n1 5 7 6 1\nEnd\n");
  Run r = run("check " + (d / "pinch.mesh"));
  CHECK(r.status == 3);
  CHECK(r.output.find("vertices whose link is not a sphere") != std::string::npos);

  // A requested structure label that no tet has is an error; a structure
  // that touches the outer surface is an obstacle, fatal with --require-ball.
  REQUIRE(run("generate cube " + (d / "c.mesh") + " --n 3").status == 0);
  r = run("check " + (d / "c.mesh") + " --inner 12");
  CHECK(r.status == 3);
  CHECK(r.output.find("structure 12: no tet has this label") != std::string::npos);
  r = run("check " + (d / "c.mesh") + " --inner 1 --require-ball");
  CHECK(r.status == 3);  // the structure is the whole mesh: it touches the outer surface
  CHECK(run("check " + (d / "c.mesh") + " --inner 1").status == 0);
}

TEST_CASE("convert between formats keeps the census, never overwrites its input", "[cli]") {
  TempDir d;
  REQUIRE(run("generate cube " + (d / "c.mesh") + " --n 3 --jitter 0.45 --seed 4").status == 0);
  const Run ref = run("check " + (d / "c.mesh") + " --json " + (d / "ref.json"));
  const std::string want = json_raw(vsdm::read_file(d / "ref.json"), "negative_ids");
  for (const char* ext : {"vtk", "msh", "node"}) {
    const std::string out = d / (std::string("c.") + ext);
    REQUIRE(run("convert " + (d / "c.mesh") + " " + out).status == 0);
    const Run r = run("check " + out + " --json " + (d / "r.json"));
    CHECK(r.status == ref.status);
    CHECK(json_raw(vsdm::read_file(d / "r.json"), "negative_ids") == want);
  }
  REQUIRE(run("convert " + (d / "c.mesh") + " " + (d / "c.vtu")).status == 0);
  CHECK(vsdm::read_file(d / "c.vtu").find("<VTKFile") != std::string::npos);
  const std::string before = vsdm::read_file(d / "c.mesh");
  CHECK(run("convert " + (d / "c.mesh") + " " + (d / "./c.mesh")).status == 2);
  CHECK(run("check " + (d / "c.mesh") + " --json " + (d / "c.mesh")).status == 2);
  CHECK(vsdm::read_file(d / "c.mesh") == before);
}

TEST_CASE("convert --reorient fixes a mirrored and a mixed-order mesh", "[cli]") {
  TempDir d;
  std::string flips;
  for (int t = 0; t < 48; ++t) flips += " --flip " + std::to_string(t);
  REQUIRE(run("generate cube " + (d / "m.mesh") + " --n 2" + flips).status == 0);
  Run r = run("check " + (d / "m.mesh"));
  CHECK(r.status == 1);  // valid, every tet negative
  CHECK(r.output.find("consistently mirrored") != std::string::npos);
  r = run("convert " + (d / "m.mesh") + " " + (d / "fixed.mesh") + " --reorient");
  CHECK(r.status == 0);
  CHECK(r.output.find("48 of 48 tets reordered") != std::string::npos);
  CHECK(run("check " + (d / "fixed.mesh")).status == 0);

  // One tet listed in the other order: bad input (exit 3), repairable.
  REQUIRE(run("generate cube " + (d / "mixed.mesh") + " --n 2 --flip 5").status == 0);
  r = run("check " + (d / "mixed.mesh"));
  CHECK(r.status == 3);
  CHECK(r.output.find("traversed the same way") != std::string::npos);
  r = run("convert " + (d / "mixed.mesh") + " " + (d / "out.mesh") + " --reorient");
  CHECK(r.status == 0);
  CHECK(r.output.find("1 of 48 tets reordered") != std::string::npos);
  CHECK(run("check " + (d / "out.mesh")).status == 0);
}

TEST_CASE("convert --reorient refuses a mesh it cannot repair", "[cli]") {
  TempDir d;
  // Two identical tets (a duplicate, not an orientation problem).
  write(d / "oor.vtk",
        "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
        "CELLS 2 10\n4 0 1 2 3\n4 0 1 2 3\nCELL_TYPES 2\n10\n10\n");
  const Run r = run("convert " + (d / "oor.vtk") + " " + (d / "out.mesh") + " --reorient");
  CHECK(r.status == 3);
  CHECK(r.output.find("same four vertices") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "out.mesh"));
}

TEST_CASE("an unwritable report path exits 5", "[cli]") {
  TempDir d;
  REQUIRE(run("generate cube " + (d / "c.mesh") + " --n 1").status == 0);
  CHECK(run("check " + (d / "c.mesh") + " --json " + (d / "no/dir/r.json")).status == 5);
}

TEST_CASE("untangle certifies its output, fixed vertices stay bit-identical", "[cli][untangle]") {
  TempDir d;
  REQUIRE(run("generate cube " + (d / "t.mesh") + " --n 8 --jitter 0.8 --seed 5").status == 0);
  CHECK(run("check " + (d / "t.mesh")).status == 1);
  const Run r = run("untangle " + (d / "t.mesh") + " " + (d / "u.vtk") + " --report " + (d / "u.json"));
  CHECK(r.status == 0);
  CHECK(r.output.find("CERTIFIED: all 3072 tets") != std::string::npos);
  // stderr is a pipe here, not a terminal: progress is plain lines.
  CHECK(r.output.find("  round 1: ") != std::string::npos);
  CHECK(r.output.find('\r') == std::string::npos);
  // An independent look at the file: the rational oracle and the boundary.
  const vsdm::TetMesh in = vsdm::read_mesh(d / "t.mesh"), out = vsdm::read_mesh(d / "u.vtk");
  REQUIRE(out.tets == in.tets);
  std::size_t moved = 0;
  for (std::size_t v = 0; v < in.points.size(); ++v) {
    bool boundary = false;
    for (double x : in.points[v]) boundary |= x == 0.0 || x == 1.0;
    if (boundary) REQUIRE(std::memcmp(&in.points[v], &out.points[v], sizeof(vsdm::Point3)) == 0);
    moved += in.points[v] != out.points[v];
  }
  CHECK(moved > 0);
  for (const vsdm::Tet& k : out.tets)
    REQUIRE(vsdm::test::rational_orientation(out.points[k[0]], out.points[k[1]], out.points[k[2]], out.points[k[3]]) ==
            vsdm::Sign::Positive);
  const std::string json = vsdm::read_file(d / "u.json");
  CHECK(json_raw(json, "certified") == "true");
  CHECK(json_int(json, "changed") == 0);
  CHECK(json_raw(json, "sha256").size() == 66);
  CHECK(run("check " + (d / "u.vtk")).status == 0);
}

TEST_CASE("untangle says so when it cannot: four fixed vertices", "[cli][untangle]") {
  TempDir d;
  vsdm::CubeMeshOptions o;
  o.n = 3;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  const std::size_t glued = vsdm::glue_tet(m, vsdm::MeshTopology::build(m).boundary_triangles()[5], -0.1, 1);
  vsdm::write_mesh(d / "g.mesh", m);
  Run r = run("untangle " + (d / "g.mesh") + " " + (d / "o.mesh") + " --report " + (d / "o.json"));
  CHECK(r.status == 1);
  CHECK(r.output.find("NOT CERTIFIED: 1 inverted") != std::string::npos);
  CHECK(r.output.find("1 tets with 4 fixed vertices") != std::string::npos);
  const std::string json = vsdm::read_file(d / "o.json");
  CHECK(json_raw(json, "certified") == "false");
  CHECK(json_int(json, "tets_all_fixed") == 1);
  CHECK(json_raw(json, "negative_ids").find(std::to_string(glued)) != std::string::npos);
  // Freeing every vertex lets method 1 move the apex back out.
  r = run("untangle " + (d / "g.mesh") + " " + (d / "o2.mesh") + " --fix none");
  CHECK(r.status == 0);
}

TEST_CASE("untangle refuses what it must not touch", "[cli][untangle]") {
  TempDir d;
  std::string flips;
  for (int t = 0; t < 48; ++t) flips += " --flip " + std::to_string(t);
  REQUIRE(run("generate cube " + (d / "m.mesh") + " --n 2" + flips).status == 0);
  Run r = run("untangle " + (d / "m.mesh") + " " + (d / "o.mesh"));
  CHECK(r.status == 3);
  CHECK(r.output.find("consistently mirrored") != std::string::npos);
  REQUIRE(run("generate cube " + (d / "x.mesh") + " --n 2 --flip 3").status == 0);
  CHECK(run("untangle " + (d / "x.mesh") + " " + (d / "o.mesh")).status == 3);
  CHECK(run("untangle " + (d / "x.mesh") + " " + (d / "x.mesh")).status == 2);
  CHECK(run("untangle " + (d / "x.mesh") + " " + (d / "o.mesh") + " --fix corners").status == 2);
  CHECK(run("untangle " + (d / "missing.mesh") + " " + (d / "o.mesh")).status == 4);
  CHECK_FALSE(fs::exists(d / "o.mesh"));
}

TEST_CASE("untangle --fix interfaces and labels keep those vertices", "[cli][untangle]") {
  TempDir d;
  vsdm::CubeMeshOptions o;
  o.n = 6;
  o.jitter = 0.7;
  o.seed = 9;
  vsdm::TetMesh m = vsdm::make_cube_mesh(o);
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (m.points[m.tets[t][0]][0] < 0.5) m.labels[t] = 2;
  vsdm::write_mesh(d / "l.mesh", m);
  const Run r = run("untangle " + (d / "l.mesh") + " " + (d / "o.mesh") + " --fix boundary --fix labels:2 --report " +
                    (d / "o.json"));
  CHECK((r.status == 0 || r.status == 1));
  const vsdm::TetMesh out = vsdm::read_mesh(d / "o.mesh");
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    if (m.labels[t] == 2)
      for (auto v : m.tets[t]) REQUIRE(std::memcmp(&m.points[v], &out.points[v], sizeof(vsdm::Point3)) == 0);
  CHECK(json_int(vsdm::read_file(d / "o.json"), "changed") == 0);
}

TEST_CASE("map-surface certifies a cube's boundary on a sphere and refuses bad targets", "[cli][map-surface]") {
  TempDir d;
  REQUIRE(run("generate cube " + (d / "c.mesh") + " --n 6").status == 0);
  write(d / "s.json", "{\"type\": \"sphere\", \"center\": [0.5, 0.5, 0.5], \"radius\": 2}\n");
  Run r = run("map-surface " + (d / "c.mesh") + " " + (d / "s.json") + " " + (d / "out.off") + " --report " +
              (d / "r.json"));
  CHECK(r.status == 0);
  CHECK(r.output.find("CERTIFIED") != std::string::npos);
  CHECK(fs::exists(d / "out.off"));
  CHECK(json_raw(vsdm::read_file(d / "r.json"), "certified") == "true");
  // A target that is not a sphere or an ellipsoid, with its line.
  write(d / "bad.json", "{\n  \"type\": \"torus\",\n  \"radius\": 1\n}\n");
  r = run("map-surface " + (d / "c.mesh") + " " + (d / "bad.json") + " " + (d / "o2.off"));
  CHECK(r.status != 0);
  CHECK(r.output.find("bad.json:2") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "o2.off"));
}

TEST_CASE("phantom splits chords by default, and split-chords does the same to an unsplit one", "[cli][chords]") {
  TempDir d;
  const Run raw = run("phantom " + (d / "raw.mesh") + " --chords none");
  REQUIRE(raw.status == 0);
  CHECK(raw.output.find("chords     ") == std::string::npos);
  const Run def = run("phantom " + (d / "def.mesh") + " --report " + (d / "def.json"));
  REQUIRE(def.status == 0);
  CHECK(def.output.find("after the splits: 0 outer chords (0 tets outside with four IMS vertices), 0 inner (0 "
                        "inside)") != std::string::npos);
  const std::vector<std::vector<std::int32_t>> structures{{12}, {51}};
  const vsdm::TetMesh m0 = vsdm::read_mesh(d / "raw.mesh");
  const vsdm::TetMesh m1 = vsdm::read_mesh(d / "def.mesh");
  const vsdm::Chords c0 = vsdm::find_chords(m0, vsdm::MeshTopology::build(m0), structures);
  const vsdm::Chords c1 = vsdm::find_chords(m1, vsdm::MeshTopology::build(m1), structures);
  // Mesh_3's phantom has both kinds; the file written has none, and the
  // report says how many there were.
  CHECK(c0.total_outer() > 0);
  CHECK(c0.total_inner() > 0);
  CHECK(c1.total_outer() == 0);
  CHECK(c1.total_inner() == 0);
  CHECK(c1.four_ims_outside == std::vector<std::size_t>{0, 0});
  CHECK(c1.four_ims_inside == std::vector<std::size_t>{0, 0});
  const std::string json = vsdm::read_file(d / "def.json");
  CHECK(json_int(json, "outer_chords") == static_cast<long long>(c0.outer[0].size()));
  CHECK(json_int(json, "inner_chords") == static_cast<long long>(c0.inner[0].size()));
  // The old vertices keep their positions and ids.
  REQUIRE(m1.points.size() > m0.points.size());
  CHECK(std::equal(m0.points.begin(), m0.points.end(), m1.points.begin()));

  // split-chords --boundary on the unsplit phantom writes the same bytes
  // (phantom splits the outer boundary's chords too).
  const Run s = run("split-chords " + (d / "raw.mesh") + " " + (d / "split.mesh") +
                    " --inner 12 --inner 51 --boundary --report " + (d / "split.json"));
  INFO(s.output);
  CHECK(s.status == 0);
  CHECK(s.output.find("verdict    MAPPABLE") != std::string::npos);
  CHECK(vsdm::read_file(d / "split.mesh") == vsdm::read_file(d / "def.mesh"));
  CHECK(json_int(vsdm::read_file(d / "split.json"), "exit_code") == 0);
  // --chords outer leaves the inner chords.
  REQUIRE(run("split-chords " + (d / "raw.mesh") + " " + (d / "outer.mesh") + " --inner 12 --inner 51 --chords outer --quiet")
              .status == 0);
  const vsdm::TetMesh mo = vsdm::read_mesh(d / "outer.mesh");
  const vsdm::Chords co = vsdm::find_chords(mo, vsdm::MeshTopology::build(mo), structures);
  CHECK(co.total_outer() == 0);
  CHECK(co.inner == c0.inner);
}

TEST_CASE("split-chords refuses bad input with clear errors", "[cli][chords]") {
  TempDir d;
  REQUIRE(run("phantom " + (d / "p.mesh") + " --chords none --quiet").status == 0);
  const std::string in = d / "p.mesh";
  const Run no_inner = run("split-chords " + in + " " + (d / "o.mesh"));
  CHECK(no_inner.status == 2);
  CHECK(no_inner.output.find("needs --inner LABELS") != std::string::npos);
  const Run over = run("split-chords " + in + " " + in + " --inner 12");
  CHECK(over.status == 2);
  CHECK(over.output.find("would overwrite the input") != std::string::npos);
  const Run sides = run("split-chords " + in + " " + (d / "o.mesh") + " --inner 12 --chords some");
  CHECK(sides.status == 2);
  CHECK(sides.output.find("--chords expects both, outer or none, found 'some'") != std::string::npos);
  const Run missing = run("split-chords " + in + " " + (d / "o.mesh") + " --inner 13");
  CHECK(missing.status == 3);
  CHECK(missing.output.find("no tet of " + in + " has label 13 (labels present: 1, 12, 51)") != std::string::npos);
  write(d / "bad.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n");
  const Run unreadable = run("split-chords " + (d / "bad.mesh") + " " + (d / "o.mesh") + " --inner 12");
  CHECK(unreadable.status == 4);
  CHECK(unreadable.output.find("bad.mesh:") != std::string::npos);
  // An inverted tet: the splits need a positive mesh.
  vsdm::TetMesh m = vsdm::read_mesh(in);
  std::swap(m.points[m.tets[0][0]], m.points[m.tets[0][1]]);
  vsdm::write_mesh(d / "inv.mesh", m);
  const Run inv = run("split-chords " + (d / "inv.mesh") + " " + (d / "o.mesh") + " --inner 12");
  CHECK(inv.status == 3);
  CHECK(inv.output.find("run vsdm untangle first") != std::string::npos);
  CHECK(!fs::exists(d / "o.mesh"));
}
