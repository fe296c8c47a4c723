"""A "head" label image from the brain segmentation: the brain (every
non-zero voxel) keeps label 2, and a shell grown around it by a distance of
R millimetres (its outside filled) gets label 1. Meshed with the brain as
the inner structure, it is a large inner structure (a third of the tets or
more) with a surface of thousands of vertices, like a head meshed from two
nested surfaces.

With --hull R the inner structure is the brain closed by a ball of radius R
mm (its sulci filled: a smooth "brain hull"), so that it can be mapped onto an
ellipsoid without folding the shell into the sulci.

    /usr/bin/python3 head_image.py BRAIN.inr.gz OUT.inr.gz [--shell MM] [--hull MM] [--pad VOXELS]
"""

import argparse

import numpy as np
from scipy import ndimage

from inr import read_inr, write_inr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("image")
    ap.add_argument("out")
    ap.add_argument("--shell", type=float, default=8.0, help="shell thickness in mm (default 8)")
    ap.add_argument("--hull", type=float, default=0.0, help="close the brain by a ball of this radius in mm (default 0: no)")
    ap.add_argument("--pad", type=int, default=16, help="voxels of background added on each side (default 16)")
    a = ap.parse_args()
    vox, spacing = read_inr(a.image)
    brain = np.pad(vox > 0, a.pad)
    sampling = (spacing[2], spacing[1], spacing[0])  # z, y, x order
    if a.hull > 0:
        # Closing by distance transforms: grow by R, then shrink by R.
        grown = ndimage.distance_transform_edt(~brain, sampling=sampling) <= a.hull
        brain = ndimage.binary_fill_holes(ndimage.distance_transform_edt(grown, sampling=sampling) > a.hull)
    # Distance from the brain in mm.
    dist = ndimage.distance_transform_edt(~brain, sampling=sampling)
    head = ndimage.binary_fill_holes(dist <= a.shell)
    out = np.zeros(brain.shape, dtype=np.uint8)
    out[head] = 1
    out[brain] = 2
    write_inr(a.out, out, spacing)
    print(f"{a.out}: {out.shape[2]} x {out.shape[1]} x {out.shape[0]} voxels, brain {int(brain.sum())}, "
          f"shell {int((out == 1).sum())} (thickness {a.shell:g} mm, brain closed by {a.hull:g} mm)")


if __name__ == "__main__":
    main()
