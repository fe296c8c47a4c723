# Defaults of workflow/Snakefile (docs/cohorts.md); override any key with
# --config KEY=VALUE or --configfile FILE.

# The folder of segmentations: one subject per file (.inr, .inr.gz, .nii,
# .nii.gz, .hdr, .mgz, .mgh; the subject is the file name without its
# extension).
images: images
# The output folder: summary.tsv, and per subject its models, reports,
# mapped mesh and logs.
out: out
# The internal structures, comma-separated; "4+43" is one structure made of
# labels 4 and 43. Each is mapped onto its own automatic inner ellipsoid.
inner: "12,51"
# The vsdm tool; empty: the build's (build/cli/vsdm beside the workflow).
vsdm: ""
# A target volume file for every subject (vsdm map --target); empty: the
# unit sphere holding one automatic ellipsoid per structure.
target: ""
# Extra options, passed as they are.
mesh_image_options: ""
prepare_options: ""   # e.g. --max-relabel-share 0.02
map_options: ""
# Threads of vsdm map (its --threads).
map_threads: 1
# Per step: memory (MB) and wall time (minutes). They are the Slurm job's
# (--mem, --time: workflow/profiles/slurm) and the limits each step runs
# under, so a step that exceeds them is a row with that reason, not a lost
# job.
resources:
  mesh_image: {mem_mb: 8000, runtime: 60}
  prepare: {mem_mb: 4000, runtime: 30}
  map: {mem_mb: 8000, runtime: 120}
