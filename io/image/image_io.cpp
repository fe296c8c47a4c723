#include "io/image/image_io.h"

#include <sys/stat.h>

#include "io/common/file_util.h"
#include "io/common/parse_error.h"
#include "io/common/sha256.h"
#include "io/common/zlib_stream.h"
#include "io/image/mgh_image.h"
#include "io/image/nifti_image.h"

namespace vsdm {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  for (std::size_t i = 0; i < tail.size(); ++i) {
    char c = s[s.size() - tail.size() + i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != tail[i]) return false;
  }
  return true;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// A file's bytes, recorded and gunzipped when compressed.
std::string load(const std::string& path, ImageInfo& info) {
  std::string data = read_file(path);
  info.files.push_back({path, data.size(), info.want_sha256 ? sha256_hex(data) : std::string()});
  if (is_gzip(data)) {
    info.gzip = true;
    data = gunzip(data, path);
  }
  return data;
}

// The other file of a .hdr / .img pair: the same stem, with or without .gz.
std::string partner(const std::string& path, const char* from, const char* to) {
  const bool gz = ends_with(path, ".gz");
  const std::string stem = path.substr(0, path.size() - (gz ? 3 : 0) - 4);
  const std::string plain = stem + to, zipped = stem + to + ".gz";
  if (exists(plain)) return plain;
  if (exists(zipped)) return zipped;
  throw ParseError(path, 0, std::string("expected the ") + to + " file of this " + from + " (" + plain + " or " +
                                zipped + "), found neither");
}

void from_nifti(const NiftiInfo& ni, ImageInfo& info) {
  info.format = std::string(to_string(ni.kind)) + (ni.pair && ni.kind != NiftiKind::Analyze ? " pair" : "");
  info.type = to_string(ni.type);
  info.bits = static_cast<int>(8 * voxel_bytes(ni.type));
  info.big_endian = ni.big_endian;
  info.affine_source = ni.affine_source;
  info.notes = ni.notes;
}

}  // namespace

LabelImage read_image(const std::string& path, ImageInfo* out) {
  ImageInfo local;
  ImageInfo& info = out ? *out : local;
  const bool want = info.want_sha256;
  info = ImageInfo{};
  info.want_sha256 = want;

  const bool named_img = ends_with(path, ".img") || ends_with(path, ".img.gz");
  if (named_img) {
    // The voxels of a pair: read the header first.
    const std::string hdr = partner(path, ".img", ".hdr");
    const std::string header = load(hdr, info);
    const std::string image = load(path, info);
    NiftiInfo ni;
    LabelImage img = parse_nifti_pair(header, image, hdr, path, &ni);
    from_nifti(ni, info);
    return img;
  }
  const std::string data = load(path, info);
  if (data.rfind("#INRIMAGE-4#{", 0) == 0) {
    InrInfo inr;
    LabelImage img = parse_inr(data, path, &inr);
    info.format = "INR";
    info.type = inr.type;
    info.bits = inr.bits;
    info.big_endian = inr.big_endian;
    info.affine_source = "the grid: VX, VY, VZ and TX, TY, TZ";
    info.notes = inr.notes;
    return img;
  }
  if (const auto kind = nifti_header_kind(data)) {
    NiftiInfo ni;
    LabelImage img;
    if (kind->pair) {
      const std::string image_path = partner(path, ".hdr", ".img");
      const std::string image = load(image_path, info);
      img = parse_nifti_pair(data, image, path, image_path, &ni);
    } else {
      img = parse_nifti(data, path, &ni);
    }
    from_nifti(ni, info);
    return img;
  }
  if (ends_with(path, ".mgh") || ends_with(path, ".mgz") || ends_with(path, ".mgh.gz")) {
    MghInfo mi;
    LabelImage img = parse_mgh(data, path, &mi);
    info.format = "MGH";
    info.type = to_string(mi.type);
    info.bits = static_cast<int>(8 * voxel_bytes(mi.type));
    info.big_endian = true;
    info.affine_source = mi.good_ras ? "vox2ras (Mdc, voxel sizes, c_ras)" : "FreeSurfer's default (goodRASFlag 0)";
    info.notes = mi.notes;
    return img;
  }
  // Named as NIfTI but not one by its bytes: the reader says what is wrong.
  if (ends_with(path, ".nii") || ends_with(path, ".nii.gz")) parse_nifti(data, path);
  if (ends_with(path, ".hdr") || ends_with(path, ".hdr.gz")) parse_nifti_pair(data, "", path, path);
  throw ParseError(path, 0,
                   "expected a label image: INR ('#INRIMAGE-4#{'), NIfTI-1 or NIfTI-2 (.nii, .nii.gz), a NIfTI or "
                   "Analyze 7.5 pair (.hdr + .img) or FreeSurfer MGH (.mgh, .mgz); found none of them");
}

}  // namespace vsdm
