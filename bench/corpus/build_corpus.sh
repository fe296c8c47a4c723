#!/usr/bin/env bash
# Builds the corpus of meshes made elsewhere (issue 12) from the project's
# own data, reproducibly: CGAL Mesh_3 through `vsdm mesh-image` and `vsdm
# phantom` with their chords left in (--chords none), TetGen and Gmsh from
# the surfaces of those meshes (a nested surface per inner structure).
#
#   bash bench/corpus/build_corpus.sh OUT [NAME...]
#
# OUT gets the meshes (OUT/meshes/), the intermediate images and surfaces
# (OUT/work/), a log per step (OUT/logs/) and OUT/manifest.tsv: one line per
# mesh, "name mesher file inner-labels" (labels comma-separated, "-" for
# none), read by run_corpus.sh. NAME... builds only those meshes (and what
# they need). Steps whose output exists are skipped, so a run can resume.
# Needs: the vsdm tool (VSDM, default build/cli/vsdm), Debian's tetgen, gmsh,
# python3-meshio, python3-numpy, python3-scipy (see bench/corpus/README.md),
# and ../shared/data (DATA, default /work/shared/data).
set -euo pipefail

[ "$#" -ge 1 ] || { echo "usage: bash bench/corpus/build_corpus.sh OUT [NAME...]" >&2; exit 2; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
here=$root/bench/corpus
out=$(mkdir -p "$1" && cd "$1" && pwd)
shift
only=("$@")
vsdm=${VSDM:-$root/build/cli/vsdm}
data=${DATA:-/work/shared/data}
py=/usr/bin/python3
for tool in "$vsdm" tetgen gmsh "$py"; do
  command -v "$tool" >/dev/null || { echo "build_corpus: $tool not found (see bench/corpus/README.md)" >&2; exit 2; }
done
mkdir -p "$out/meshes" "$out/work" "$out/logs"
manifest=$out/manifest.tsv
: >"$manifest.tmp"

wanted() {
  [ "${#only[@]}" -eq 0 ] && return 0
  local n
  for n in "${only[@]}"; do [ "$n" = "$1" ] && return 0; done
  return 1
}

# step NAME LOG CMD...: runs CMD unless the file NAME exists, logging to LOG.
step() {
  local target=$1 log=$2
  shift 2
  [ -e "$target" ] && return 0
  echo "== $(date +%T) $(basename "$target")"
  "$@" >"$out/logs/$log.log" 2>&1 || { echo "build_corpus: step for $target failed, see $out/logs/$log.log" >&2; exit 1; }
}

add() { printf '%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" >>"$manifest.tmp"; }

# --- CGAL Mesh_3 (vsdm mesh-image, vsdm phantom), chords left in ---------
brain=$data/brain_seg.inr.gz
m3() {  # name size seed [extra...]
  local name=$1 size=$2 seed=$3
  shift 3
  wanted "$name" || return 0
  step "$out/meshes/$name.mesh" "$name" "$vsdm" mesh-image "$brain" "$out/meshes/$name.mesh" --inner 12 --inner 51 \
    --chords none --size "$size" --seed "$seed" "$@"
  add "$name" "Mesh_3" "meshes/$name.mesh" "12,51"
}
m3 brain_m3_s3 3 1
m3 brain_m3_s3_seed2 3 2
m3 brain_m3_s3_seed3 3 3
m3 brain_m3_s2.5 2.5 1
m3 brain_m3_s2 2 1
m3 brain_m3_s3.5 3.5 1
m3 brain_m3_s4 4 1
m3 brain_m3_s4_seed2 4 2
if wanted liver_m3; then
  step "$out/meshes/liver_m3.mesh" liver_m3 "$vsdm" mesh-image "$data/liver.inr.gz" "$out/meshes/liver_m3.mesh" \
    --organ 255 --chords none
  add liver_m3 "Mesh_3" meshes/liver_m3.mesh -
fi
for spec in "phantom_m3 5000" "phantom_m3_40k 40000" "phantom_m3_900k 900000"; do
  set -- $spec
  wanted "$1" || continue
  step "$out/meshes/$1.mesh" "$1" "$vsdm" phantom "$out/meshes/$1.mesh" --size "$2" --chords none
  add "$1" "Mesh_3" "meshes/$1.mesh" "12,51"
done

# Heads: a shell of 8 mm around the brain (label 1), the brain as the inner
# structure (label 2); "headhull": the brain closed by a 12 mm ball first
# (sulci filled), meshed with 2 mm cells inside.
need_head() {  # image-name extra-args...
  local name=$1
  shift
  step "$out/work/$name.inr.gz" "$name-image" "$py" "$here/head_image.py" "$brain" "$out/work/$name.inr.gz" "$@"
}
if wanted head_m3 || wanted head_tetgen || wanted head_gmsh; then
  need_head head
  step "$out/work/head_m3.mesh" head_m3 "$vsdm" mesh-image "$out/work/head.inr.gz" "$out/work/head_m3.mesh" --inner 2 \
    --chords none
  if wanted head_m3; then
    ln -sf ../work/head_m3.mesh "$out/meshes/head_m3.mesh"
    add head_m3 "Mesh_3" meshes/head_m3.mesh 2
  fi
fi
if wanted headhull_m3 || wanted headhull_tetgen || wanted headhull_gmsh; then
  need_head headhull --hull 12
  step "$out/work/headhull_m3.mesh" headhull_m3 "$vsdm" mesh-image "$out/work/headhull.inr.gz" \
    "$out/work/headhull_m3.mesh" --inner 2 --inner-size 2 --chords none
  if wanted headhull_m3; then
    ln -sf ../work/headhull_m3.mesh "$out/meshes/headhull_m3.mesh"
    add headhull_m3 "Mesh_3" meshes/headhull_m3.mesh 2
  fi
fi

# --- TetGen and Gmsh from the surfaces of a Mesh_3 mesh ------------------
# surfaces SOURCE NAME LABELS: NAME.poly (TetGen), NAME_k.stl + NAME.geo (Gmsh).
surfaces() {
  local inner=()
  local l
  for l in ${3//,/ }; do inner+=(--inner "$l"); done
  step "$out/work/$2.poly" "$2-surfaces" "$py" "$here/surfaces.py" "$1" "$out/work/$2" "${inner[@]}"
}
# tetgen NAME SURFACES LABELS SWITCHES: TetGen's -p (the surfaces), -q
# (quality), -A (region attributes = labels), then its .node/.ele read by
# vsdm convert --reorient (TetGen's orientation convention is the opposite).
tg() {
  local name=$1 surf=$2 labels=$3 switches=$4
  wanted "$name" || return 0
  step "$out/work/$name.1.ele" "$name-tetgen" bash -c \
    "cp '$out/work/$surf.poly' '$out/work/$name.poly' && tetgen -$switches '$out/work/$name.poly'"
  step "$out/meshes/$name.mesh" "$name-convert" "$vsdm" convert "$out/work/$name.1.node" "$out/meshes/$name.mesh" --reorient
  add "$name" "TetGen" "meshes/$name.mesh" "$labels"
}
# gm NAME SURFACES LABELS SIZE: Gmsh's 3D Delaunay mesher in the volumes of
# the .geo, mesh size at most SIZE (model units), one thread, MSH 2.2.
gm() {
  local name=$1 surf=$2 labels=$3 size=$4
  wanted "$name" || return 0
  step "$out/meshes/$name.msh" "$name-gmsh" gmsh "$out/work/$surf.geo" -3 -nt 1 -format msh22 \
    -clmax "$size" -o "$out/meshes/$name.msh"
  add "$name" "Gmsh" "meshes/$name.msh" "$labels"
}

if wanted brain_tetgen || wanted brain_tetgen_q12 || wanted brain_tetgen_a2 || wanted brain_gmsh || wanted brain_gmsh_2; then
  wanted brain_m3_s3 || step "$out/meshes/brain_m3_s3.mesh" brain_m3_s3 "$vsdm" mesh-image "$brain" \
    "$out/meshes/brain_m3_s3.mesh" --inner 12 --inner 51 --chords none
  surfaces "$out/meshes/brain_m3_s3.mesh" brain_surf 12,51
fi
tg brain_tetgen brain_surf 12,51 pqAQ
tg brain_tetgen_q12 brain_surf 12,51 pq1.2AQ
tg brain_tetgen_a2 brain_surf 12,51 pqAQa2
gm brain_gmsh brain_surf 12,51 4
gm brain_gmsh_2 brain_surf 12,51 2.5

if wanted phantom_tetgen || wanted phantom_tetgen_a || wanted phantom_gmsh; then
  wanted phantom_m3_40k || step "$out/meshes/phantom_m3_40k.mesh" phantom_m3_40k "$vsdm" phantom \
    "$out/meshes/phantom_m3_40k.mesh" --size 40000 --chords none
  surfaces "$out/meshes/phantom_m3_40k.mesh" phantom_surf 12,51
fi
tg phantom_tetgen phantom_surf 12,51 pqAQ
tg phantom_tetgen_a phantom_surf 12,51 pqAQa20
gm phantom_gmsh phantom_surf 12,51 8

if wanted liver_tetgen || wanted liver_gmsh; then
  wanted liver_m3 || step "$out/meshes/liver_m3.mesh" liver_m3 "$vsdm" mesh-image "$data/liver.inr.gz" \
    "$out/meshes/liver_m3.mesh" --organ 255 --chords none
  surfaces "$out/meshes/liver_m3.mesh" liver_surf ""
fi
tg liver_tetgen liver_surf - pqAQ
gm liver_gmsh liver_surf - 6

if wanted head_tetgen || wanted head_gmsh; then surfaces "$out/work/head_m3.mesh" head_surf 2; fi
tg head_tetgen head_surf 2 pqAQ
gm head_gmsh head_surf 2 6
if wanted headhull_tetgen || wanted headhull_gmsh; then surfaces "$out/work/headhull_m3.mesh" headhull_surf 2; fi
tg headhull_tetgen headhull_surf 2 pqAQ
gm headhull_gmsh headhull_surf 2 5

# --- The HuBMAP kidney (kidney_image.py): another source and another organ,
# nine inner structures (the renal pyramids, labels 11-19) in a kidney with
# a deep dent at the hilum. Voxels of 0.5 mm from the glTF surfaces, then
# Mesh_3 at 2 mm, and TetGen and Gmsh from that mesh's surfaces.
kidney_labels=11,12,13,14,15,16,17,18,19
if wanted kidney_m3 || wanted kidney_tetgen || wanted kidney_gmsh; then
  step "$out/work/kidney.inr.gz" kidney-image "$py" "$here/kidney_image.py" "$data/VH_M_Kidney_L.glb" \
    "$out/work/kidney.inr.gz"
  kidney_inner=()
  for l in ${kidney_labels//,/ }; do kidney_inner+=(--inner "$l"); done
  step "$out/work/kidney_m3.mesh" kidney_m3 "$vsdm" mesh-image "$out/work/kidney.inr.gz" "$out/work/kidney_m3.mesh" \
    "${kidney_inner[@]}" --size 2 --chords none
  if wanted kidney_m3; then
    ln -sf ../work/kidney_m3.mesh "$out/meshes/kidney_m3.mesh"
    add kidney_m3 "Mesh_3" meshes/kidney_m3.mesh "$kidney_labels"
  fi
  surfaces "$out/work/kidney_m3.mesh" kidney_surf "$kidney_labels"
fi
tg kidney_tetgen kidney_surf "$kidney_labels" pqAQ
gm kidney_gmsh kidney_surf "$kidney_labels" 3

# --- Hand-made defects (defects.py): tets relabelled into structure 12 of a
# valid Mesh_3 mesh: a one-tet island, a pinch at a vertex and at an edge, a
# chain to the outer boundary, a handle. prepare must repair each or refuse.
defect() {  # name source kind
  local name=$1 src=$2 kind=$3
  wanted "$name" || return 0
  if [ "$src" = phantom_m3 ]; then
    step "$out/meshes/$src.mesh" "$src" "$vsdm" phantom "$out/meshes/$src.mesh" --size 5000 --chords none
  else
    step "$out/meshes/$src.mesh" "$src" "$vsdm" mesh-image "$brain" "$out/meshes/$src.mesh" --inner 12 --inner 51 \
      --chords none --size 4 --seed 1
  fi
  step "$out/meshes/$name.mesh" "$name" "$py" "$here/defects.py" "$out/meshes/$src.mesh" 12 "$kind" \
    "$out/meshes/$name.mesh"
  add "$name" "hand-made ($src)" "meshes/$name.mesh" "12,51"
}
for kind in island vertex edge boundary handle; do
  defect "phantom_$kind" phantom_m3 "$kind"
  defect "brain_$kind" brain_m3_s4 "$kind"
done

mv "$manifest.tmp" "$manifest"
echo "build_corpus: $(wc -l <"$manifest") meshes listed in $manifest"
