#include "io/image/nifti_image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "io/common/double_format.h"
#include "io/common/parse_error.h"

namespace vsdm {

const char* to_string(NiftiKind k) {
  switch (k) {
    case NiftiKind::Nifti1: return "NIfTI-1";
    case NiftiKind::Nifti2: return "NIfTI-2";
    case NiftiKind::Analyze: return "Analyze 7.5";
  }
  return "?";
}

namespace {

constexpr std::size_t kNifti1Size = 348;
constexpr std::size_t kNifti2Size = 540;
constexpr std::string_view kMagic2Single("n+2\0\r\n\032\n", 8);
constexpr std::string_view kMagic2Pair("ni2\0\r\n\032\n", 8);

/// Words of the header in the file's byte order.
class Fields {
 public:
  Fields(std::string_view b, bool big) : b_(b), big_(big) {}
  std::uint64_t word(std::size_t at, std::size_t n) const {
    std::uint64_t w = 0;
    for (std::size_t i = 0; i < n; ++i)
      w = (w << 8) | static_cast<unsigned char>(b_[at + (big_ ? i : n - 1 - i)]);
    return w;
  }
  std::int64_t i16(std::size_t at) const { return static_cast<std::int16_t>(word(at, 2)); }
  std::int64_t i32(std::size_t at) const { return static_cast<std::int32_t>(word(at, 4)); }
  std::int64_t i64(std::size_t at) const { return static_cast<std::int64_t>(word(at, 8)); }
  double f32(std::size_t at) const {
    const auto u = static_cast<std::uint32_t>(word(at, 4));
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  double f64(std::size_t at) const {
    const std::uint64_t u = word(at, 8);
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  }

 private:
  std::string_view b_;
  bool big_;
};

/// The header fields vsdm uses, from either version.
struct Header {
  NiftiKind kind = NiftiKind::Nifti1;
  bool pair = false;
  bool big = false;
  std::int64_t dim[8] = {};
  std::int64_t datatype = 0, bitpix = 0;
  double pixdim[8] = {};
  double vox_offset = 0;
  double scl_slope = 0, scl_inter = 0;
  double funused1 = 0;  // Analyze: SPM's scale factor
  std::int64_t qform_code = 0, sform_code = 0;
  double quatern[3] = {}, qoffset[3] = {};
  double srow[3][4] = {};
  std::size_t size = 0;  // sizeof_hdr
};

std::optional<bool> big_endian_of(std::string_view b, std::uint32_t size) {
  if (b.size() < 4) return std::nullopt;
  if (Fields(b, false).word(0, 4) == size) return false;
  if (Fields(b, true).word(0, 4) == size) return true;
  return std::nullopt;
}

[[noreturn]] void fail(const std::string& name, const std::string& message) { throw ParseError(name, 0, message); }

std::string quoted(std::string_view s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\0') break;
    out += static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f ? c : '?';
  }
  return out + "'";
}

Header read_header(std::string_view b, const std::string& name) {
  Header h;
  const std::optional<bool> big1 = big_endian_of(b, kNifti1Size);
  const std::optional<bool> big2 = big_endian_of(b, kNifti2Size);
  if (!big1 && !big2) {
    const std::string found = b.size() < 4 ? "a " + std::to_string(b.size()) + "-byte file"
                                           : "sizeof_hdr " + std::to_string(Fields(b, false).i32(0));
    fail(name, "expected a NIfTI-1 or Analyze 7.5 header (sizeof_hdr 348) or a NIfTI-2 header (540), found " + found);
  }
  h.size = big1 ? kNifti1Size : kNifti2Size;
  h.big = big1 ? *big1 : *big2;
  if (b.size() < h.size)
    fail(name, "expected a " + std::to_string(h.size) + "-byte header, found " + std::to_string(b.size()) +
                   " bytes (truncated)");
  const Fields f(b, h.big);
  if (h.size == kNifti1Size) {
    const std::string_view magic = b.substr(344, 4);
    if (magic == std::string_view("n+1\0", 4)) {
      h.kind = NiftiKind::Nifti1;
    } else if (magic == std::string_view("ni1\0", 4)) {
      h.kind = NiftiKind::Nifti1;
      h.pair = true;
    } else {
      h.kind = NiftiKind::Analyze;  // Analyze 7.5 has no magic (smin is there)
      h.pair = true;
    }
    for (int d = 0; d < 8; ++d) h.dim[d] = f.i16(40 + 2 * static_cast<std::size_t>(d));
    h.datatype = f.i16(70);
    h.bitpix = f.i16(72);
    for (int d = 0; d < 8; ++d) h.pixdim[d] = f.f32(76 + 4 * static_cast<std::size_t>(d));
    h.vox_offset = f.f32(108);
    if (h.kind == NiftiKind::Analyze) {
      h.funused1 = f.f32(112);
      return h;
    }
    h.scl_slope = f.f32(112);
    h.scl_inter = f.f32(116);
    h.qform_code = f.i16(252);
    h.sform_code = f.i16(254);
    for (int k = 0; k < 3; ++k) {
      h.quatern[k] = f.f32(256 + 4 * static_cast<std::size_t>(k));
      h.qoffset[k] = f.f32(268 + 4 * static_cast<std::size_t>(k));
      for (int c = 0; c < 4; ++c)
        h.srow[k][c] = f.f32(280 + 16 * static_cast<std::size_t>(k) + 4 * static_cast<std::size_t>(c));
    }
    return h;
  }
  const std::string_view magic = b.substr(4, 8);
  if (magic == kMagic2Single) {
    h.pair = false;
  } else if (magic == kMagic2Pair) {
    h.pair = true;
  } else {
    fail(name, "expected the NIfTI-2 magic \"n+2\" or \"ni2\" (with its \\r\\n\\032\\n) after sizeof_hdr 540, found " +
                   quoted(magic));
  }
  h.kind = NiftiKind::Nifti2;
  h.datatype = f.i16(12);
  h.bitpix = f.i16(14);
  for (int d = 0; d < 8; ++d) h.dim[d] = f.i64(16 + 8 * static_cast<std::size_t>(d));
  for (int d = 0; d < 8; ++d) h.pixdim[d] = f.f64(104 + 8 * static_cast<std::size_t>(d));
  const std::int64_t off = f.i64(168);
  h.vox_offset = static_cast<double>(off);
  if (off < 0 || off > (std::int64_t(1) << 53)) fail(name, "expected vox_offset >= 0, found " + std::to_string(off));
  h.scl_slope = f.f64(176);
  h.scl_inter = f.f64(184);
  h.qform_code = f.i32(344);
  h.sform_code = f.i32(348);
  for (int k = 0; k < 3; ++k) {
    h.quatern[k] = f.f64(352 + 8 * static_cast<std::size_t>(k));
    h.qoffset[k] = f.f64(376 + 8 * static_cast<std::size_t>(k));
    for (int c = 0; c < 4; ++c)
      h.srow[k][c] = f.f64(400 + 32 * static_cast<std::size_t>(k) + 8 * static_cast<std::size_t>(c));
  }
  return h;
}

struct TypeCode {
  std::int64_t code;
  VoxelType type;
};
// NIfTI's DT_* codes; Analyze 7.5 has only the first five.
constexpr TypeCode kTypes[] = {{2, VoxelType::UInt8},     {4, VoxelType::Int16},    {8, VoxelType::Int32},
                               {16, VoxelType::Float32},  {64, VoxelType::Float64}, {256, VoxelType::Int8},
                               {512, VoxelType::UInt16},  {768, VoxelType::UInt32}, {1024, VoxelType::Int64},
                               {1280, VoxelType::UInt64}};

const char* unsupported_type(std::int64_t code) {
  switch (code) {
    case 1: return "binary (1 bit)";
    case 32: return "complex64";
    case 128: return "RGB24";
    case 1536: return "float128";
    case 1792: return "complex128";
    case 2048: return "complex256";
    case 2304: return "RGBA32";
    default: return nullptr;
  }
}

std::string code_name(std::int64_t code) {
  static const char* const kNames[] = {"unknown", "scanner", "aligned", "talairach", "mni", "template"};
  return "code " + std::to_string(code) + (code >= 0 && code <= 5 ? std::string(", ") + kNames[code] : std::string());
}

// The qform (method 2): rotation from the quaternion (b, c, d), a >= 0
// (nifti1_io's nifti_quatern_to_mat44), columns scaled by pixdim, the third
// by qfac = pixdim[0] (0 counts as 1).
Affine3 qform_affine(const Header& h, const std::string& name) {
  double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
  const double n2 = b * b + c * c + d * d;
  if (!(n2 <= 1 + 1e-5))
    fail(name, "expected a qform quaternion (quatern_b, quatern_c, quatern_d) of norm at most 1, found norm " +
                   format_double(std::sqrt(n2)));
  double a = 1 - n2;
  if (a < 1e-7) {
    // A 180-degree rotation: a = 0, (b, c, d) normalised.
    const double s = 1 / std::sqrt(n2);
    b *= s, c *= s, d *= s, a = 0;
  } else {
    a = std::sqrt(a);
  }
  const double r[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                          {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
                          {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
  const double qfac = h.pixdim[0] < 0 ? -1.0 : 1.0;
  const double scale[3] = {h.pixdim[1], h.pixdim[2], qfac * h.pixdim[3]};
  Affine3 m{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) m[i][j] = r[i][j] * scale[j];
    m[i][3] = h.qoffset[i];
  }
  return m;
}

void check_pixdim(const Header& h, const std::string& name, const char* why) {
  for (int d = 1; d <= 3; ++d)
    if (!(std::isfinite(h.pixdim[d]) && h.pixdim[d] > 0))
      fail(name, "expected pixdim[" + std::to_string(d) + "] > 0 (" + why + "), found " + format_double(h.pixdim[d]));
}

LabelImage build(const Header& h, std::string_view data, const std::string& name, NiftiInfo* info) {
  NiftiInfo ni;
  ni.kind = h.kind;
  ni.pair = h.pair;
  ni.big_endian = h.big;
  // Dimensions: one 3D volume.
  if (h.dim[0] < 1 || h.dim[0] > 7) fail(name, "expected dim[0] (the number of dimensions) in 1..7, found " + std::to_string(h.dim[0]));
  std::int64_t dims[3];
  for (int d = 1; d <= 3; ++d) {
    dims[d - 1] = d <= h.dim[0] ? h.dim[d] : 1;
    if (dims[d - 1] < 1 || dims[d - 1] > kMaxImageDim)
      fail(name, "expected dim[" + std::to_string(d) + "] in 1..65535, found " + std::to_string(dims[d - 1]));
  }
  for (int d = 4; d <= h.dim[0]; ++d)
    if (h.dim[d] != 1)
      fail(name, "expected one 3D volume (dim[" + std::to_string(d) + "] = 1), found dim[" + std::to_string(d) + "] = " +
                     std::to_string(h.dim[d]) + ": a series of volumes is not a label image");
  // The voxel type.
  const TypeCode* tc = nullptr;
  for (const TypeCode& t : kTypes)
    if (t.code == h.datatype) tc = &t;
  if (h.kind == NiftiKind::Analyze && h.datatype > 64) tc = nullptr;
  if (!tc) {
    const char* u = unsupported_type(h.datatype);
    fail(name, "expected an integer or real voxel type (datatype 2, 4, 8, 16, 64" +
                   std::string(h.kind == NiftiKind::Analyze ? "" : ", 256, 512, 768, 1024, 1280") + "), found datatype " +
                   std::to_string(h.datatype) + (u ? std::string(" (") + u + ")" : std::string()));
  }
  ni.type = tc->type;
  if (h.bitpix != static_cast<std::int64_t>(8 * voxel_bytes(tc->type)))
    fail(name, "expected bitpix " + std::to_string(8 * voxel_bytes(tc->type)) + " for datatype " +
                   std::to_string(h.datatype) + " (" + to_string(tc->type) + "), found " + std::to_string(h.bitpix));
  // Where the voxels are, and that exactly they follow.
  const std::size_t min_offset = h.pair ? 0 : h.size + 4;
  if (!(std::isfinite(h.vox_offset) && std::floor(h.vox_offset) == h.vox_offset && h.vox_offset >= min_offset &&
        h.vox_offset <= static_cast<double>(std::numeric_limits<std::uint32_t>::max()) * 1024))
    fail(name, "expected vox_offset to be a whole number >= " + std::to_string(min_offset) +
                   (h.pair ? "" : " (after the header and its 4 extension bytes)") + ", found " +
                   format_double(h.vox_offset));
  const auto offset = static_cast<std::uint64_t>(h.vox_offset);
  const std::uint64_t voxels = static_cast<std::uint64_t>(dims[0]) * static_cast<std::uint64_t>(dims[1]) *
                               static_cast<std::uint64_t>(dims[2]);
  const std::uint64_t need = voxels * voxel_bytes(tc->type);
  const std::uint64_t have = data.size() > offset ? data.size() - offset : 0;
  if (data.size() < offset || have != need)
    fail(name, "expected " + std::to_string(need) + " bytes of voxel data at vox_offset " + std::to_string(offset) + " (" +
                   std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " " +
                   to_string(tc->type) + "), found " + std::to_string(have) + (have < need ? " (truncated?)" : ""));
  if (!h.pair && offset > h.size + 4 && data[h.size] != 0)
    ni.notes.push_back("header extensions (" + std::to_string(offset - h.size - 4) + " bytes) ignored");
  // Scaling: scl_slope 0 (or not finite) means none.
  if (h.kind != NiftiKind::Analyze && std::isfinite(h.scl_slope) && h.scl_slope != 0 &&
      !(h.scl_slope == 1 && h.scl_inter == 0)) {
    if (!std::isfinite(h.scl_inter)) fail(name, "expected a finite scl_inter, found " + format_double(h.scl_inter));
    ni.scaling = {true, h.scl_slope, h.scl_inter};
    ni.notes.push_back("voxels scaled by scl_slope " + format_double(h.scl_slope) + " and scl_inter " +
                       format_double(h.scl_inter));
  }
  if (h.kind == NiftiKind::Analyze && h.funused1 != 0 && h.funused1 != 1)
    ni.notes.push_back("funused1 (SPM's scale factor) = " + format_double(h.funused1) + " ignored: labels are read as stored");

  // The affine, as nibabel chooses it.
  Affine3 a{};
  if (h.kind == NiftiKind::Analyze) {
    check_pixdim(h, name, "the voxel size");
    a = grid_affine({h.pixdim[1], h.pixdim[2], h.pixdim[3]}, {0, 0, 0});
    ni.affine_source = "pixdim (Analyze 7.5 holds no orientation: voxel (i, j, k) at (i dx, j dy, k dz) mm)";
  } else if (h.sform_code > 0) {
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 4; ++c) a[r][c] = h.srow[r][c];
    ni.affine_source = "sform (" + code_name(h.sform_code) + ")";
    if (h.qform_code > 0) ni.notes.push_back("the qform (" + code_name(h.qform_code) + ") is not used: the sform comes first, as in nibabel");
  } else if (h.qform_code > 0) {
    check_pixdim(h, name, "the qform scales by it");
    a = qform_affine(h, name);
    ni.affine_source = "qform (" + code_name(h.qform_code) + (h.pixdim[0] < 0 ? ", qfac -1" : "") + ")";
  } else {
    check_pixdim(h, name, "the voxel size");
    a = grid_affine({h.pixdim[1], h.pixdim[2], h.pixdim[3]}, {0, 0, 0});
    ni.affine_source = "pixdim (qform_code and sform_code 0: NIfTI method 1, voxel (i, j, k) at (i dx, j dy, k dz) mm)";
  }

  LabelImage img;
  img.nx = dims[0];
  img.ny = dims[1];
  img.nz = dims[2];
  try {
    set_world_affine(img, a);
  } catch (const std::invalid_argument& e) {
    fail(name, std::string("expected a usable voxel-to-world affine, found: ") + e.what() + " (from the " +
                   ni.affine_source + ")");
  }
  decode_voxels(img, reinterpret_cast<const unsigned char*>(data.data() + offset), tc->type, h.big, ni.scaling, name,
                to_string(tc->type));
  if (info) *info = std::move(ni);
  return img;
}

}  // namespace

std::optional<NiftiHeaderKind> nifti_header_kind(std::string_view b) {
  if (const auto big = big_endian_of(b, kNifti1Size); big && b.size() >= kNifti1Size) {
    const std::string_view magic = b.substr(344, 4);
    if (magic == std::string_view("n+1\0", 4)) return NiftiHeaderKind{NiftiKind::Nifti1, false};
    if (magic == std::string_view("ni1\0", 4)) return NiftiHeaderKind{NiftiKind::Nifti1, true};
    return NiftiHeaderKind{NiftiKind::Analyze, true};
  }
  if (const auto big = big_endian_of(b, kNifti2Size); big && b.size() >= 12) {
    const std::string_view magic = b.substr(4, 8);
    if (magic == kMagic2Single) return NiftiHeaderKind{NiftiKind::Nifti2, false};
    if (magic == kMagic2Pair) return NiftiHeaderKind{NiftiKind::Nifti2, true};
  }
  return std::nullopt;
}

LabelImage parse_nifti(std::string_view bytes, const std::string& name, NiftiInfo* info) {
  const Header h = read_header(bytes, name);
  if (h.pair)
    fail(name, std::string("expected a single-file NIfTI (magic \"n+1\" or \"n+2\"), found a ") +
                   (h.kind == NiftiKind::Analyze ? "header without magic (Analyze 7.5)" : "pair header") +
                   ": its voxels are in a separate .img file; name the .hdr");
  return build(h, bytes, name, info);
}

LabelImage parse_nifti_pair(std::string_view header, std::string_view image, const std::string& header_name,
                            const std::string& image_name, NiftiInfo* info) {
  const Header h = read_header(header, header_name);
  if (!h.pair)
    fail(header_name, "expected a pair header (magic \"ni1\" or \"ni2\", or Analyze 7.5), found a single-file NIfTI "
                      "header (magic \"n+1\" or \"n+2\"): read it as .nii");
  return build(h, image, image_name, info);
}

std::string nifti2_string(const LabelImage& img) {
  if (img.nx < 1 || img.ny < 1 || img.nz < 1 || img.labels.size() != img.size())
    throw std::logic_error("nifti2_string: the image's dimensions and labels disagree");
  std::int64_t lo = 0, hi = 0;
  for (const std::int32_t l : img.labels) {
    lo = std::min<std::int64_t>(lo, l);
    hi = std::max<std::int64_t>(hi, l);
  }
  std::int16_t datatype = 8;  // int32
  if (lo >= 0 && hi <= 255) datatype = 2;
  else if (lo >= -32768 && hi <= 32767) datatype = 4;
  const std::size_t width = datatype == 2 ? 1 : datatype == 4 ? 2 : 4;
  constexpr std::size_t kOffset = 544;
  std::string out(kOffset + img.size() * width, '\0');
  const auto put = [&](std::size_t at, std::uint64_t w, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out[at + i] = static_cast<char>((w >> (8 * i)) & 0xff);
  };
  const auto put_f64 = [&](std::size_t at, double x) {
    std::uint64_t w;
    std::memcpy(&w, &x, 8);
    put(at, w, 8);
  };
  put(0, kNifti2Size, 4);
  out.replace(4, 8, kMagic2Single);
  put(12, static_cast<std::uint16_t>(datatype), 2);
  put(14, 8 * width, 2);
  const std::int64_t dim[8] = {3, img.nx, img.ny, img.nz, 1, 1, 1, 1};
  for (std::size_t d = 0; d < 8; ++d) put(16 + 8 * d, static_cast<std::uint64_t>(dim[d]), 8);
  const double pixdim[8] = {1, img.spacing[0], img.spacing[1], img.spacing[2], 1, 1, 1, 1};
  for (std::size_t d = 0; d < 8; ++d) put_f64(104 + 8 * d, pixdim[d]);
  put(168, kOffset, 8);
  put_f64(176, 1.0);  // scl_slope 1, scl_inter 0: no scaling
  put(348, 2, 4);     // sform_code 2 (aligned); qform_code 0
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 4; ++c) put_f64(400 + 32 * r + 8 * c, img.affine[r][c]);
  out[500] = 2;  // xyzt_units: mm
  for (std::size_t v = 0; v < img.size(); ++v)
    put(kOffset + v * width, static_cast<std::uint32_t>(img.labels[v]), width);
  return out;
}

}  // namespace vsdm
