"""Reading and writing INRIMAGE-4 label images (.inr, .inr.gz), uint8 only.

The format: a text header of "KEY=VALUE" lines between "#INRIMAGE-4#{" and
"##}", padded with newlines to a multiple of 256 bytes, then the voxels,
x fastest. Only what the corpus needs: one channel of unsigned 8-bit voxels.
"""

import gzip

import numpy as np


def read_inr(path):
    """Returns (voxels[z, y, x] as uint8, (vx, vy, vz) spacing)."""
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rb") as f:
        data = f.read()
    end = data.find(b"##}\n")
    if not data.startswith(b"#INRIMAGE-4#{") or end < 0:
        raise ValueError(f"{path}: not an INRIMAGE-4 file")
    header_len = (end + 4 + 255) // 256 * 256
    fields = {}
    for line in data[:end].decode("ascii").splitlines()[1:]:
        if "=" in line:
            k, v = line.split("=", 1)
            fields[k.strip()] = v.strip()
    if fields.get("TYPE") != "unsigned fixed" or fields.get("PIXSIZE") != "8 bits" or fields.get("VDIM", "1") != "1":
        raise ValueError(f"{path}: only one-channel unsigned 8-bit images are supported")
    nx, ny, nz = (int(fields[k]) for k in ("XDIM", "YDIM", "ZDIM"))
    vox = np.frombuffer(data, dtype=np.uint8, count=nx * ny * nz, offset=header_len).reshape(nz, ny, nx)
    spacing = tuple(float(fields.get(k, "1")) for k in ("VX", "VY", "VZ"))
    return vox.copy(), spacing


def write_inr(path, vox, spacing):
    """Writes voxels[z, y, x] (uint8) with the given (vx, vy, vz) spacing."""
    nz, ny, nx = vox.shape
    lines = ["#INRIMAGE-4#{", f"XDIM={nx}", f"YDIM={ny}", f"ZDIM={nz}", "VDIM=1", "TYPE=unsigned fixed",
             "PIXSIZE=8 bits", "SCALE=2**0", "CPU=decm", f"VX={spacing[0]:g}", f"VY={spacing[1]:g}",
             f"VZ={spacing[2]:g}"]
    head = ("\n".join(lines) + "\n").encode("ascii")
    head += b"\n" * ((256 - (len(head) + 4) % 256) % 256) + b"##}\n"
    body = np.ascontiguousarray(vox, dtype=np.uint8).tobytes()
    opener = gzip.open if path.endswith(".gz") else open
    tmp = path + ".tmp"
    with opener(tmp, "wb") as f:
        f.write(head + body)
    import os
    os.replace(tmp, path)
