#!/usr/bin/env python3
"""Small synthetic segmentations to try the cohort workflow on
(docs/cohorts.md; its CI run uses them):

  make_test_images.py FOLDER

writes three gzip'd label images, in two of the formats vsdm mesh-image reads:
  sub-01.inr.gz  INRIMAGE-4, a 40^3 label image, 2 mm voxels: an ellipsoidal
                 organ (label 1) holding two ellipsoidal structures, 12 and 51
  sub-02.nii.gz  NIfTI-1, another subject: other sizes, positions and a tilt,
                 2.5 mm voxels, placed in world millimetres by its sform
  sub-03.inr.gz  INRIMAGE-4, not a segmentation: a float image of intensities (as an
                 MRI scan is), which mesh-image refuses; its row of the
                 summary says why

Needs numpy (Debian python3-numpy).
"""
import gzip
import os
import struct
import sys

import numpy as np


def inr_bytes(voxels, spacing, pixel_type, bits):
    """INRIMAGE-4: a header of KEY=VALUE lines padded to 256 bytes, then
    the voxels x fastest (numpy's C order of a (z, y, x) array)."""
    nz, ny, nx = voxels.shape
    header = ("#INRIMAGE-4#{\nXDIM=%d\nYDIM=%d\nZDIM=%d\nVDIM=1\nTYPE=%s\nPIXSIZE=%d bits\nCPU=decm\n"
              "VX=%r\nVY=%r\nVZ=%r\n" % (nx, ny, nz, pixel_type, bits, *map(float, spacing)))
    header += "\n" * (256 - len("##}\n") - len(header)) + "##}\n"
    return header.encode("ascii") + voxels.astype(voxels.dtype.newbyteorder("<")).tobytes()


def nifti1_bytes(voxels, spacing, origin):
    """NIfTI-1, one file: the 348-byte header (uint8 voxels, the sform of
    the voxel size and `origin`, no qform), 4 bytes of no extension, then
    the voxels x fastest (numpy's C order of a (z, y, x) array)."""
    nz, ny, nx = voxels.shape
    h = bytearray(348)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, nx, ny, nz, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 2, 8)  # datatype uint8, bitpix
    struct.pack_into("<8f", h, 76, 1.0, *map(float, spacing), 1, 1, 1, 1)
    struct.pack_into("<fff", h, 108, 352.0, 1.0, 0.0)  # vox_offset, scl_slope, scl_inter
    struct.pack_into("<B", h, 123, 2)  # xyzt_units: millimetres
    struct.pack_into("<hh", h, 252, 0, 2)  # qform_code 0, sform_code 2 (aligned)
    for row in range(3):
        srow = [0.0, 0.0, 0.0, float(origin[row])]
        srow[row] = float(spacing[row])
        struct.pack_into("<4f", h, 280 + 16 * row, *srow)
    h[344:348] = b"n+1\0"
    return bytes(h) + bytes(4) + voxels.astype(np.uint8).tobytes()


def organ(n, h, axes, structures, tilt=0.0):
    """An n^3 image with voxel size h (mm): label 1 inside the ellipsoid of
    semi-axes `axes` (mm, about the centre), each (label, centre, axes) of
    `structures` inside its own ellipsoid; the organ is tilted by `tilt`
    radians about z."""
    z, y, x = (np.mgrid[0:n, 0:n, 0:n] - (n - 1) / 2.0) * h
    c, s = np.cos(tilt), np.sin(tilt)
    x, y = c * x + s * y, -s * x + c * y
    image = np.zeros((n, n, n), np.uint8)
    image[(x / axes[0]) ** 2 + (y / axes[1]) ** 2 + (z / axes[2]) ** 2 <= 1] = 1
    for label, centre, a in structures:
        inside = sum(((v - c0) / r) ** 2 for v, c0, r in zip((x, y, z), centre, a)) <= 1
        image[inside] = label
    return image


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    folder = argv[1]
    os.makedirs(folder, exist_ok=True)
    images = {
        "sub-01": inr_bytes(organ(40, 2.0, (34, 28, 24), [(12, (-13, 2, 0), (7, 9, 6)), (51, (13, 0, 1), (7, 8, 6))]),
                            (2.0, 2.0, 2.0), "unsigned fixed", 8),
        "sub-02.nii": nifti1_bytes(organ(36, 2.5, (38, 30, 27),
                                         [(12, (-15, -3, 2), (8, 10, 7)), (51, (14, -1, 0), (8, 9, 7))], tilt=0.3),
                                   (2.5, 2.5, 2.5), (-44.5, 12.5, 7.25)),
        "sub-03": inr_bytes((np.random.default_rng(3).random((30, 30, 30)) * 1000).astype(np.float32),
                            (1.0, 1.0, 1.0), "float", 32),
    }
    for name, data in images.items():
        path = os.path.join(folder, name + (".gz" if name.endswith(".nii") else ".inr.gz"))
        with open(path + ".tmp", "wb") as f:
            f.write(gzip.compress(data, mtime=0))
        os.replace(path + ".tmp", path)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
