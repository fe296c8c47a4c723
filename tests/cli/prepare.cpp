// vsdm prepare, run as a user runs it: a repaired model that vsdm map
// certifies, every change in the report, and the bad-input catalogue
// (exit status, message, no output file).
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <catch2/catch.hpp>

#include "io/common/file_util.h"
#include "io/mesh/mesh_io.h"
#include "kernel/generate/cube_mesh.h"
#include "tests/support/labelled_cube.h"
#include "tests/support/run_vsdm.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;

using vsdm::test::Run;
using vsdm::test::TempDir;
using vsdm::test::run;

namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A 6^3 Kuhn cube, structure 12 a 2^3 block with a one-tet island, every
// tet's vertex order mirrored.
vsdm::TetMesh island_model(std::int32_t& island) {
  vsdm::TetMesh m = vsdm::test::labelled_cube(
      6, [](int i, int j, int k) { return i >= 1 && i <= 2 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1; });
  island = -1;
  for (std::size_t t = 0; t < m.tets.size() && island < 0; ++t)
    if (vsdm::test::cell_of(m, t, 6) == std::array<int, 3>{4, 3, 3}) island = static_cast<std::int32_t>(t);
  m.labels[island] = 12;
  for (std::size_t t = 0; t < m.tets.size(); ++t) vsdm::flip_tet(m, t);
  return m;
}

}  // namespace

TEST_CASE("prepare repairs order, island and chords, reports each, and check accepts the result", "[cli][prepare]") {
  TempDir d;
  std::int32_t island = -1;
  const vsdm::TetMesh in = island_model(island);
  vsdm::write_mesh(d / "in.mesh", in);
  const Run bad = run("check " + (d / "in.mesh") + " --inner 12 --require-ball");
  CHECK(bad.status != 0);
  const Run r = run("prepare " + (d / "in.mesh") + " " + (d / "out.mesh") + " --inner 12 --max-relabel-share 0.1 --report " +
                    (d / "r.json"));
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("order      mirrored: every tet's vertices 2 and 3 swapped") != std::string::npos);
  CHECK(r.output.find("structure  12: 49 tets, 2 pieces") != std::string::npos);
  CHECK(r.output.find("relabel    1 tets relabelled:\n             tet " + std::to_string(island) + " 12 -> 1 (cut") !=
        std::string::npos);
  CHECK(r.output.find("tets without a free vertex") != std::string::npos);
  CHECK(r.output.find("verdict    MAPPABLE") != std::string::npos);
  const std::string json = vsdm::read_file(d / "r.json");
  CHECK(json.find("\"tet\": " + std::to_string(island)) != std::string::npos);
  CHECK(json.find("\"cause\": \"cut\"") != std::string::npos);
  CHECK(json.find("\"reordered\": 1296") != std::string::npos);
  CHECK(json.find("\"relabelled_applied\": true") != std::string::npos);
  CHECK(occurrences(json, "\"old_label\"") == 1);
  const vsdm::TetMesh out = vsdm::read_mesh(d / "out.mesh");
  CHECK(out.labels[island] == 1);
  CHECK(std::equal(in.points.begin(), in.points.end(), out.points.begin()));
  const Run ok = run("check " + (d / "out.mesh") + " --inner 12 --require-ball");
  INFO(ok.output);
  CHECK(ok.status == 0);
}

TEST_CASE("prepare takes a structure's sharp tip out by default, keeps it with --keep-tips, and check warns of it",
          "[cli][prepare]") {
  // A 2^3 block with one tet glued on by a face (the repair test's spike):
  // a ball, sharp at the tet's far vertex (a Kuhn tet's solid angle there,
  // 1/48 or 1/16 of the sphere).
  TempDir d;
  vsdm::TetMesh m = vsdm::test::labelled_cube(
      6, [](int i, int j, int k) { return i >= 2 && i <= 3 && j >= 2 && j <= 3 && k >= 2 && k <= 3 ? 12 : 1; });
  const std::int32_t spike = vsdm::test::tet_on_low_x_face(m, 6, 4, 2, 2);
  REQUIRE(spike >= 0);
  m.labels[spike] = 12;
  vsdm::write_mesh(d / "in.mesh", m);
  const Run c = run("check " + (d / "in.mesh") + " --inner 12");
  INFO(c.output);
  CHECK(c.status == 0);  // a warning, not an error
  CHECK(c.output.find("warning    1 surface vertices of structure 12 where it is sharp") != std::string::npos);

  const Run kept = run("prepare " + (d / "in.mesh") + " " + (d / "kept.mesh") +
                       " --inner 12 --max-relabel-share 0.1 --keep-tips --report " + (d / "k.json"));
  INFO(kept.output);
  REQUIRE(kept.status == 0);
  CHECK(vsdm::read_mesh(d / "kept.mesh").labels[spike] == 12);
  CHECK(kept.output.find("1 sharp vertices") != std::string::npos);  // still in the mesh written
  CHECK(vsdm::read_file(d / "k.json").find("\"blunt_share\": 0,") != std::string::npos);

  // The default and --blunt-tips, its explicit name, make the same mesh.
  for (const std::string flag : {"", " --blunt-tips"}) {
    const Run r = run("prepare " + (d / "in.mesh") + " " + (d / "out.mesh") + " --inner 12 --max-relabel-share 0.1" +
                      flag + " --report " + (d / "r.json"));
    INFO(flag << r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("tet " + std::to_string(spike) + " 12 -> 1 (sharp_tip") != std::string::npos);
    CHECK(r.output.find("1 sharp surface vertices (the sharpest filled") != std::string::npos);  // the repair's note
    CHECK(r.output.find("sharp vertices (the sharpest,") == std::string::npos);  // none left in the mesh written
    const std::string json = vsdm::read_file(d / "r.json");
    CHECK(json.find("\"cause\": \"sharp_tip\"") != std::string::npos);
    CHECK(json.find("\"blunt_share\": 0.1") != std::string::npos);
    CHECK(vsdm::read_mesh(d / "out.mesh").labels[spike] == 1);
  }

  // Over the budget (the spike is 1/48 of the block): the tip stays, the
  // mesh is still written, and the note names the budget that would take it.
  const Run tight = run("prepare " + (d / "in.mesh") + " " + (d / "tight.mesh") + " --inner 12");
  INFO(tight.output);
  REQUIRE(tight.status == 0);
  CHECK(vsdm::read_mesh(d / "tight.mesh").labels[spike] == 12);
  CHECK(tight.output.find("the 1 tets at sharp tips stay: with them, the repair would relabel") != std::string::npos);
  CHECK(tight.output.find("a budget of 0.03 (--max-relabel-share) would let them leave") != std::string::npos);

  const Run both = run("prepare " + (d / "in.mesh") + " " + (d / "both.mesh") + " --inner 12 --blunt-tips --keep-tips");
  CHECK(both.status == 2);
  CHECK(both.output.find("--blunt-tips and --keep-tips contradict each other") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(d / "both.mesh"));
}

TEST_CASE("prepare trims the stubs a repair leaves, keeps them with --keep-stubs, and says which", "[cli][prepare]") {
  // A 3^3 block of an 8^3 cube with a chain of tets from it to the
  // boundary (the repair test's): phase 1 takes the chain's tets on the
  // boundary out, the rest of the chain hangs by one face after another.
  TempDir d;
  vsdm::TetMesh m = vsdm::test::labelled_cube(
      8, [](int i, int j, int k) { return i >= 3 && i <= 5 && j >= 3 && j <= 5 && k >= 3 && k <= 5 ? 12 : 1; });
  const std::vector<std::int32_t> chain = vsdm::test::chain_to_boundary(m, 8, 2, 4, 4, 12, 1);
  REQUIRE(chain.size() >= 4);
  for (const std::int32_t t : chain) m.labels[t] = 12;
  vsdm::write_mesh(d / "in.mesh", m);

  const Run r = run("prepare " + (d / "in.mesh") + " " + (d / "out.mesh") + " --inner 12 --max-relabel-share 1 --report " +
                    (d / "r.json"));
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("tets left hanging by one face where tets left it (stubs, volume") != std::string::npos);
  const std::string json = vsdm::read_file(d / "r.json");
  for (const std::int32_t t : chain) CHECK(occurrences(json, "\"tet\": " + std::to_string(t) + ",") == 1);  // the chain gone, whole
  CHECK(occurrences(json, "\"tet\": ") == chain.size());
  CHECK(json.find("\"trim_stubs\": true") != std::string::npos);
  CHECK(occurrences(json, "\"cause\": \"stub\"") + occurrences(json, "\"cause\": \"outer_contact\"") == chain.size());

  // With --keep-tips too: the chain left hanging is a sharp tip, which the
  // default's phase 4 would take as well.
  const Run k = run("prepare " + (d / "in.mesh") + " " + (d / "kept.mesh") +
                    " --inner 12 --max-relabel-share 1 --keep-stubs --keep-tips --report " + (d / "k.json"));
  INFO(k.output);
  REQUIRE(k.status == 0);
  CHECK(k.output.find("stubs") == std::string::npos);
  const std::string kj = vsdm::read_file(d / "k.json");
  const std::size_t left = occurrences(kj, "\"tet\": ");
  CHECK(left > 0);
  CHECK(left < chain.size());  // the chain's tets on the boundary only
  CHECK(kj.find("\"trim_stubs\": false") != std::string::npos);
  CHECK(kj.find("\"cause\": \"stub\"") == std::string::npos);
}

TEST_CASE("prepare then map certifies the phantom as Mesh_3 left it", "[cli][prepare]") {
  TempDir d;
  REQUIRE(run("phantom " + (d / "raw.mesh") + " --chords none --quiet").status == 0);
  const Run p = run("prepare " + (d / "raw.mesh") + " " + (d / "ready.mesh") + " --inner 12 --inner 51");
  INFO(p.output);
  REQUIRE(p.status == 0);
  std::ofstream(d / "ball.json") << R"({"outer": {"type": "sphere", "center": [0, 0, 0], "radius": 1},
    "inner": [{"label": 12, "shape": "auto"}, {"label": 51, "shape": "auto"}]})";
  const Run m = run("map " + (d / "ready.mesh") + " --target " + (d / "ball.json") + " -o " + (d / "mapped.mesh") + " --quiet");
  INFO(m.output);
  CHECK(m.status == 0);
  CHECK(m.output.find("CERTIFIED") != std::string::npos);

  // split-chords --boundary is prepare's chord step alone: the same file
  // here, where nothing else needs a repair.
  const Run s = run("split-chords " + (d / "raw.mesh") + " " + (d / "split.mesh") + " --inner 12 --inner 51 --boundary --report " +
                    (d / "split.json"));
  INFO(s.output);
  CHECK(s.status == 0);
  CHECK(vsdm::read_file(d / "split.mesh") == vsdm::read_file(d / "ready.mesh"));
  const std::string json = vsdm::read_file(d / "split.json");
  const std::size_t after = json.find("\"boundary_after\"");
  REQUIRE(after != std::string::npos);
  CHECK(json.find("\"tets_without_free_vertex\": 0", after) != std::string::npos);
  CHECK(json.find("\"tets_without_free_vertex\": 0") == json.find("\"tets_without_free_vertex\": 0", after));
}

TEST_CASE("prepare refuses bad input clearly and writes nothing", "[cli][prepare]") {
  TempDir d;
  vsdm::TetMesh block = vsdm::test::labelled_cube(
      4, [](int i, int j, int k) { return i >= 1 && i <= 2 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1; });
  vsdm::write_mesh(d / "block.mesh", block);
  const std::string in = d / "block.mesh", out = d / "o.mesh";
  const auto refused = [&](const std::string& args, int status, const std::string& message) {
    const Run r = run(args);
    INFO(r.output);
    CHECK(r.status == status);
    CHECK(r.output.find(message) != std::string::npos);
    CHECK(!fs::exists(out));
  };
  SECTION("usage") {
    refused("prepare " + in, 2, "prepare takes an input and an output mesh file");
    refused("prepare " + in + " " + in + " --inner 12", 2, "would overwrite the input");
    refused("prepare " + in + " " + out + " --inner 12 --report " + in, 2, "--report would overwrite the input");
    refused("prepare " + in + " " + out + " --inner 12 --inner 12,51", 2, "label 12 is given to --inner twice");
    refused("prepare " + in + " " + out + " --inner 12 --chords some", 2, "--chords expects both, outer or none");
    refused("prepare " + in + " " + out + " --inner 12 --max-relabel-share 2", 2, "--max-relabel-share");
    refused("prepare " + in + " " + out + " --inner x", 2, "--inner");
  }
  SECTION("an absent label") {
    refused("prepare " + in + " " + out + " --inner 12 --inner 13", 3,
            "no tet has label 13 (labels present: 1, 12)");
  }
  SECTION("unreadable input") {
    std::ofstream(d / "bad.mesh") << "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n";
    refused("prepare " + (d / "bad.mesh") + " " + out + " --inner 12", 4, "bad.mesh:");
    refused("prepare " + (d / "missing.mesh") + " " + out + " --inner 12", 4, "missing.mesh");
  }
  SECTION("an invalid mesh") {
    vsdm::CubeMeshOptions o;
    o.n = 2;
    o.keep_cell = [](int i, int j, int k) { return i == j && j == k; };  // two cells sharing a vertex
    vsdm::TetMesh m = vsdm::make_cube_mesh(o);
    m.labels.assign(m.tets.size(), 12);
    vsdm::write_mesh(d / "pinched.mesh", m);
    refused("prepare " + (d / "pinched.mesh") + " " + out + " --inner 12", 3, "is not a valid tet mesh");
  }
  SECTION("tangled geometry") {
    vsdm::CubeMeshOptions o;
    o.n = 5;
    o.jitter = 0.7;
    vsdm::write_mesh(d / "tangled.mesh", vsdm::make_cube_mesh(o));
    refused("prepare " + (d / "tangled.mesh") + " " + out, 3, "vsdm untangle");
  }
  SECTION("a repair over the budget, with the report saying what it would have done") {
    vsdm::TetMesh m = vsdm::test::labelled_cube(
        4, [](int i, int j, int k) { return i <= 1 && j >= 1 && j <= 2 && k >= 1 && k <= 2 ? 12 : 1; });
    vsdm::write_mesh(d / "touch.mesh", m);
    refused("prepare " + (d / "touch.mesh") + " " + out + " --inner 12 --report " + (d / "r.json"), 3,
            "more than the budget of 1 % of a label's volume");
    const std::string json = vsdm::read_file(d / "r.json");
    CHECK(json.find("\"code\": \"structure_repair\"") != std::string::npos);
    CHECK(json.find("\"relabelled_applied\": false") != std::string::npos);
    CHECK(occurrences(json, "\"cause\": \"outer_contact\"") == 24);
    // With a budget that allows it, the same repair is made.
    const Run r = run("prepare " + (d / "touch.mesh") + " " + out + " --inner 12 --max-relabel-share 0.6 --quiet");
    CHECK(r.status == 0);
    CHECK(fs::exists(out));
  }
  SECTION("an output that cannot be written") {
    const Run r = run("prepare " + in + " " + (d / "no/such/dir/o.mesh") + " --inner 12");
    CHECK(r.status == 5);
  }
}

TEST_CASE("map names vsdm prepare for what prepare repairs", "[cli][prepare]") {
  TempDir d;
  std::ofstream(d / "ball.json") << R"({"outer": {"type": "sphere", "center": [0, 0, 0], "radius": 1},
    "inner": [{"label": 12, "shape": "auto"}]})";
  std::int32_t island = -1;
  vsdm::TetMesh m = island_model(island);  // mirrored, with an island
  vsdm::TetMesh mirrored = m;
  mirrored.labels[island] = 1;
  vsdm::write_mesh(d / "mirrored.mesh", mirrored);
  for (std::size_t t = 0; t < m.tets.size(); ++t) vsdm::flip_tet(m, t);  // positive again, with the island
  vsdm::write_mesh(d / "island.mesh", m);
  m.labels[island] = 1;
  vsdm::flip_tet(m, 3);
  vsdm::write_mesh(d / "mixed.mesh", m);
  for (const auto& [file, text] : {std::pair<std::string, std::string>{"mirrored.mesh", "mirrored; vsdm prepare reorients it"},
                                   {"island.mesh", "vsdm prepare repairs the structures' surfaces"},
                                   {"mixed.mesh", "vsdm prepare makes the vertex order consistent"}}) {
    const Run r = run("map " + (d / file) + " --target " + (d / "ball.json") + " -o " + (d / "o.mesh"));
    INFO(r.output);
    CHECK(r.status == 3);
    CHECK(r.output.find(text) != std::string::npos);
    CHECK(!fs::exists(d / "o.mesh"));
  }
}
