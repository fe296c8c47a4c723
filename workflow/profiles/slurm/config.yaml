# Snakemake 7 profile for Slurm (docs/cohorts.md, "On a Slurm cluster"):
#
#   snakemake -s workflow/Snakefile --profile workflow/profiles/slurm \
#             --config images=IMAGES out=OUT inner=12,51
#
# Run it on the login node (in tmux or screen: it submits one job per step
# and subject and waits for them), from a folder on the shared file system.
# Each step is a job with the step's threads, memory and time; status.py
# asks sacct how a job ended, so a job that Slurm kills is seen as failed at
# once rather than waited for. Add your site's options (--partition,
# --account, --qos) to the sbatch line.
cluster: >-
  mkdir -p logs/slurm &&
  sbatch
  --parsable
  --job-name=vsdm-{rule}-{wildcards.subject}
  --cpus-per-task={threads}
  --mem={resources.mem_mb}M
  --time={resources.runtime}
  --output=logs/slurm/{rule}-{wildcards.subject}-%j.log
cluster-status: status.py
cluster-cancel: scancel
# At most this many jobs queued or running at once, submitted at most this
# many per second: a 1000-subject cohort is 3000 jobs.
jobs: 200
max-jobs-per-second: 5
max-status-checks-per-second: 2
# The shared file system may show a job's outputs late.
latency-wait: 120
# A failed subject is a row of the summary, not a failed job (a step writes
# its status whatever vsdm says); a job is failed only when Slurm killed it
# or the node died: rerun it once, go on with the others meanwhile.
restart-times: 1
keep-going: true
rerun-incomplete: true
printshellcmds: true
# Per-rule resources: memory in MB and wall time in minutes; the defaults
# are the workflow's (workflow/config.yaml, "resources"). The steps run
# under the same limits, so a step that exceeds them is a row with that
# reason. Raise map's for fine meshes (300k tets: about 2 GB, an hour).
set-resources:
  - mesh_image:mem_mb=8000
  - mesh_image:runtime=60
  - prepare:mem_mb=4000
  - prepare:runtime=30
  - map:mem_mb=8000
  - map:runtime=120
