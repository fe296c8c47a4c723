#include "io/image/label_image.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "io/common/double_format.h"
#include "io/common/file_util.h"
#include "io/common/parse_error.h"
#include "io/common/text_scanner.h"
#include "io/common/zlib_stream.h"
#include "io/image/voxel_data.h"

namespace vsdm {

LabelImage make_label_image(std::int64_t nx, std::int64_t ny, std::int64_t nz, std::array<double, 3> spacing,
                            std::array<double, 3> origin) {
  if (nx < 1 || ny < 1 || nz < 1 || nx > kMaxImageDim || ny > kMaxImageDim || nz > kMaxImageDim)
    throw std::invalid_argument("make_label_image: every dimension must be in [1, 65535]");
  LabelImage img;
  img.nx = nx;
  img.ny = ny;
  img.nz = nz;
  img.spacing = spacing;
  img.origin = origin;
  img.affine = grid_affine(spacing, origin);
  img.labels.assign(img.size(), 0);
  return img;
}

Affine3 grid_affine(const std::array<double, 3>& spacing, const std::array<double, 3>& origin) {
  Affine3 a{};
  for (std::size_t r = 0; r < 3; ++r) {
    a[r][r] = spacing[r];
    a[r][3] = origin[r];
  }
  return a;
}

bool world_is_grid(const LabelImage& image) { return image.affine == grid_affine(image.spacing, image.origin); }

double affine_determinant(const Affine3& a) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

void set_world_affine(LabelImage& image, const Affine3& a) {
  for (const auto& row : a)
    for (const double x : row)
      if (!std::isfinite(x)) throw std::invalid_argument("the voxel-to-world affine has a non-finite entry");
  const double det = affine_determinant(a);
  if (!std::isfinite(det) || det == 0) throw std::invalid_argument("the voxel-to-world affine is singular");
  bool diagonal = true;
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c)
      if (r == c ? !(a[r][c] > 0) : a[r][c] != 0) diagonal = false;
  for (std::size_t c = 0; c < 3; ++c) {
    image.spacing[c] = diagonal ? a[c][c] : std::sqrt(a[0][c] * a[0][c] + a[1][c] * a[1][c] + a[2][c] * a[2][c]);
    image.origin[c] = diagonal ? a[c][3] : 0.0;
  }
  image.affine = a;
}

Point3 grid_to_world(const LabelImage& image, const Point3& p) {
  if (world_is_grid(image)) return p;
  // The grid frame is index * spacing + origin.
  double index[3];
  for (std::size_t c = 0; c < 3; ++c) index[c] = (p[c] - image.origin[c]) / image.spacing[c];
  Point3 w;
  for (std::size_t r = 0; r < 3; ++r)
    w[r] = image.affine[r][0] * index[0] + image.affine[r][1] * index[1] + image.affine[r][2] * index[2] +
           image.affine[r][3];
  return w;
}

namespace {

constexpr std::string_view kMagic = "#INRIMAGE-4#{";
// A header longer than this is not a header: stop looking for "##}".
constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

// One KEY=VALUE field of the header, with the line it came from.
struct Field {
  std::string_view value;
  std::size_t line = 0;
};

struct Header {
  std::optional<Field> xdim, ydim, zdim, vdim, type, pixsize, cpu, scale;
  std::optional<Field> vx, vy, vz, tx, ty, tz;
  std::vector<std::string> notes;  // fields read past
  std::size_t end_line = 0;   // the "##}" line
  std::size_t bytes = 0;      // header length, data start
};

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& expected, std::string_view found) {
  throw ParseError(name, line, "expected " + expected + ", found " + TextScanner::quote(found));
}

Header scan_header(std::string_view bytes, const std::string& name) {
  Header h;
  std::size_t pos = 0, line = 0;
  const auto next_line = [&]() -> std::optional<std::string_view> {
    if (pos >= bytes.size()) return std::nullopt;
    const std::size_t nl = bytes.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? bytes.size() : nl;
    std::string_view l = bytes.substr(pos, end - pos);
    pos = nl == std::string_view::npos ? bytes.size() : nl + 1;
    ++line;
    return l;
  };

  const auto first = next_line();
  if (!first || trim(*first) != kMagic) {
    const std::string expected = "'#INRIMAGE-4#{' (an INR label image)";
    if (!first) throw ParseError(name, 1, "expected " + expected + ", found end of file");
    fail(name, 1, expected, *first);
  }
  const std::pair<const char*, std::optional<Field> Header::*> keys[] = {
      {"XDIM", &Header::xdim}, {"YDIM", &Header::ydim},   {"ZDIM", &Header::zdim},   {"VDIM", &Header::vdim},
      {"TYPE", &Header::type}, {"PIXSIZE", &Header::pixsize}, {"CPU", &Header::cpu}, {"SCALE", &Header::scale},
      {"VX", &Header::vx},     {"VY", &Header::vy},       {"VZ", &Header::vz},       {"TX", &Header::tx},
      {"TY", &Header::ty},     {"TZ", &Header::tz}};
  for (;;) {
    if (pos > kMaxHeaderBytes)
      throw ParseError(name, line, "expected the header to end with a line '##}' within the first " +
                                       std::to_string(kMaxHeaderBytes) + " bytes");
    const auto l = next_line();
    if (!l) throw ParseError(name, line, "expected a line '##}' ending the header, found end of file");
    const std::string_view t = trim(*l);
    if (t.substr(0, 3) == "##}") {
      if (pos == bytes.size() && (bytes.empty() || bytes.back() != '\n'))
        throw ParseError(name, line, "expected a newline after '##}', found end of file");
      h.end_line = line;
      h.bytes = pos;
      return h;
    }
    if (t.empty() || t.front() == '#') continue;  // padding, comments (user strings)
    const std::size_t eq = t.find('=');
    if (eq == std::string_view::npos) fail(name, line, "a header field KEY=VALUE or '##}'", t);
    const std::string_view key = trim(t.substr(0, eq));
    const std::string_view value = trim(t.substr(eq + 1));
    bool known = false;
    for (const auto& k : keys) {
      if (key != k.first) continue;
      known = true;
      std::optional<Field>& slot = h.*(k.second);
      if (slot)
        throw ParseError(name, line, std::string(k.first) + " is given twice (lines " + std::to_string(slot->line) +
                                         " and " + std::to_string(line) + ")");
      slot = Field{value, line};
    }
    // XO/YO/ZO (a centre) are not used; a rotation (RX/RY/RZ) is not
    // applied: voxel positions are origin + index * spacing. Other fields
    // are ignored, as CGAL does; both with a note.
    if (known || key == "XO" || key == "YO" || key == "ZO") continue;
    if (key == "RX" || key == "RY" || key == "RZ") {
      const auto r = parse_double(value);
      if (!r || *r != 0)
        h.notes.push_back(std::string(key) + "=" + std::string(value) + " (line " + std::to_string(line) +
                          ") ignored: the rotation is not applied, voxels are at origin + index * spacing");
      continue;
    }
    h.notes.push_back("unknown header field " + TextScanner::quote(key) + " (line " + std::to_string(line) +
                      ") ignored");
  }
}

std::int64_t dim_value(const std::optional<Field>& f, const char* key, const Header& h, const std::string& name,
                       std::int64_t fallback) {
  if (!f) {
    if (fallback > 0) return fallback;
    throw ParseError(name, h.end_line, std::string("expected a field ") + key + "= before the end of the header");
  }
  std::int64_t v = 0;
  const auto r = std::from_chars(f->value.data(), f->value.data() + f->value.size(), v);
  if (r.ec != std::errc() || r.ptr != f->value.data() + f->value.size() || v < 1 || v > kMaxImageDim)
    fail(name, f->line, std::string("a whole number in [1, 65535] for ") + key, f->value);
  return v;
}

double real_value(const std::optional<Field>& f, const char* key, const std::string& name, double fallback,
                  bool positive) {
  if (!f) return fallback;
  const auto v = parse_double(f->value);
  if (!v || !std::isfinite(*v) || (positive && !(*v > 0)))
    fail(name, f->line, std::string(positive ? "a positive number (mm) for " : "a finite number (mm) for ") + key,
         f->value);
  return *v;
}

enum class Kind { Unsigned, Signed, Float };

}  // namespace

LabelImage parse_inr(std::string_view bytes, const std::string& name, InrInfo* info) {
  const Header h = scan_header(bytes, name);
  LabelImage img;
  img.nx = dim_value(h.xdim, "XDIM", h, name, 0);
  img.ny = dim_value(h.ydim, "YDIM", h, name, 0);
  img.nz = dim_value(h.zdim, "ZDIM", h, name, 0);
  if (h.vdim) {
    const std::int64_t vdim = dim_value(h.vdim, "VDIM", h, name, 1);
    if (vdim != 1)
      throw ParseError(name, h.vdim->line,
                       "expected VDIM=1 (one label per voxel), found VDIM=" + std::to_string(vdim) +
                           ": vector images are not label images");
  }
  if (!h.type) throw ParseError(name, h.end_line, "expected a field TYPE= before the end of the header");
  Kind kind;
  if (h.type->value == "unsigned fixed") kind = Kind::Unsigned;
  else if (h.type->value == "signed fixed") kind = Kind::Signed;
  else if (h.type->value == "float") kind = Kind::Float;
  else fail(name, h.type->line, "TYPE=unsigned fixed, signed fixed or float", h.type->value);
  if (!h.pixsize) throw ParseError(name, h.end_line, "expected a field PIXSIZE= before the end of the header");
  int bits = 0;
  {
    const std::string_view p = h.pixsize->value;
    const auto r = std::from_chars(p.data(), p.data() + p.size(), bits);
    if (r.ec != std::errc() || trim(std::string_view(r.ptr, static_cast<std::size_t>(p.data() + p.size() - r.ptr))) != "bits" ||
        (bits != 8 && bits != 16 && bits != 32 && bits != 64))
      fail(name, h.pixsize->line, "PIXSIZE=8, 16, 32 or 64 bits", p);
  }
  if (kind == Kind::Float && bits < 32)
    fail(name, h.pixsize->line, "PIXSIZE=32 bits or 64 bits for TYPE=float", h.pixsize->value);
  bool big = false;
  if (h.cpu) {
    const std::string_view c = h.cpu->value;
    if (c == "decm" || c == "alpha" || c == "pc") big = false;
    else if (c == "sun" || c == "sgi") big = true;
    else fail(name, h.cpu->line, "CPU=decm, alpha, pc (little endian), sun or sgi (big endian)", c);
  } else if (bits > 8) {
    throw ParseError(name, h.end_line,
                     "expected a field CPU= (the byte order of the " + std::to_string(bits) + "-bit voxels)");
  }
  img.spacing = {real_value(h.vx, "VX", name, 1.0, true), real_value(h.vy, "VY", name, 1.0, true),
                 real_value(h.vz, "VZ", name, 1.0, true)};
  img.origin = {real_value(h.tx, "TX", name, 0.0, false), real_value(h.ty, "TY", name, 0.0, false),
                real_value(h.tz, "TZ", name, 0.0, false)};

  // The voxel count must match the bytes that follow, before allocating.
  const std::uint64_t voxels = static_cast<std::uint64_t>(img.nx) * static_cast<std::uint64_t>(img.ny) *
                               static_cast<std::uint64_t>(img.nz);
  const std::uint64_t need = voxels * static_cast<std::uint64_t>(bits / 8);
  const std::uint64_t have = bytes.size() - h.bytes;
  if (have != need)
    throw ParseError(name, 0,
                     "expected " + std::to_string(need) + " bytes of voxel data after the " + std::to_string(h.bytes) +
                         "-byte header (" + std::to_string(img.nx) + " x " + std::to_string(img.ny) + " x " +
                         std::to_string(img.nz) + " voxels of " + std::to_string(bits) + " bits), found " +
                         std::to_string(have) + (have < need ? " (truncated?)" : ""));

  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + h.bytes);
  const std::string type = std::string(h.type->value) + " " + std::to_string(bits) + " bits";
  static const VoxelType kTypes[3][4] = {
      {VoxelType::UInt8, VoxelType::UInt16, VoxelType::UInt32, VoxelType::UInt64},
      {VoxelType::Int8, VoxelType::Int16, VoxelType::Int32, VoxelType::Int64},
      {VoxelType::Float32, VoxelType::Float32, VoxelType::Float32, VoxelType::Float64}};
  const int width = bits == 8 ? 0 : bits == 16 ? 1 : bits == 32 ? 2 : 3;
  decode_voxels(img, data, kTypes[static_cast<int>(kind)][width], big, {}, name,
                kind == Kind::Float ? std::string("TYPE=float") : type);
  img.affine = grid_affine(img.spacing, img.origin);

  if (info) {
    info->type = std::string(h.type->value);
    info->bits = bits;
    info->big_endian = big;
    info->header_bytes = h.bytes;
    info->notes = h.notes;
    if (h.bytes % 256 != 0)
      info->notes.push_back("the header is " + std::to_string(h.bytes) +
                            " bytes long, not a multiple of 256 (read as written)");
    if (h.scale && h.scale->value != "2**0")
      info->notes.push_back("SCALE=" + std::string(h.scale->value) + " ignored: labels are read as stored");
  }
  return img;
}

LabelImage read_label_image(const std::string& path, InrInfo* info) {
  std::string data = read_file(path);
  const bool gz = is_gzip(data);
  if (gz) data = gunzip(data, path);
  LabelImage img = parse_inr(data, path, info);
  if (info) info->gzip = gz;
  return img;
}

std::string inr_string(const LabelImage& img) {
  if (img.nx < 1 || img.ny < 1 || img.nz < 1 || img.labels.size() != img.size())
    throw std::logic_error("inr_string: the image's dimensions and labels disagree");
  std::int64_t lo = 0, hi = 0;
  for (std::int32_t l : img.labels) {
    lo = std::min<std::int64_t>(lo, l);
    hi = std::max<std::int64_t>(hi, l);
  }
  std::string type;
  int bits;
  if (lo >= 0 && hi <= 255) type = "unsigned fixed", bits = 8;
  else if (lo >= 0 && hi <= 65535) type = "unsigned fixed", bits = 16;
  else if (lo >= -128 && hi <= 127) type = "signed fixed", bits = 8;
  else if (lo >= -32768 && hi <= 32767) type = "signed fixed", bits = 16;
  else type = "signed fixed", bits = 32;

  std::string h = std::string(kMagic) + "\n";
  h += "XDIM=" + std::to_string(img.nx) + "\nYDIM=" + std::to_string(img.ny) + "\nZDIM=" + std::to_string(img.nz) +
       "\nVDIM=1\nTYPE=" + type + "\nPIXSIZE=" + std::to_string(bits) + " bits\nSCALE=2**0\nCPU=decm\n";
  const char* vkeys[3] = {"VX=", "VY=", "VZ="};
  const char* tkeys[3] = {"TX=", "TY=", "TZ="};
  for (int a = 0; a < 3; ++a) h += vkeys[a] + format_double(img.spacing[a]) + "\n";
  for (int a = 0; a < 3; ++a)
    if (img.origin[a] != 0.0) h += tkeys[a] + format_double(img.origin[a]) + "\n";
  // Pad with newlines so that the header, "##}\n" included, fills whole
  // 256-byte blocks.
  const std::size_t total = (h.size() + 4 + 255) / 256 * 256;
  h.append(total - 4 - h.size(), '\n');
  h += "##}\n";

  const std::size_t n = img.size();
  const std::size_t w = static_cast<std::size_t>(bits / 8);
  std::string out = h;
  out.resize(h.size() + n * w);
  unsigned char* p = reinterpret_cast<unsigned char*>(out.data() + h.size());
  for (std::size_t v = 0; v < n; ++v) {
    // Little endian, whatever the host.
    const std::uint32_t u = static_cast<std::uint32_t>(img.labels[v]);
    for (std::size_t b = 0; b < w; ++b) p[v * w + b] = static_cast<unsigned char>(u >> (8 * b));
  }
  return out;
}

void write_label_image(const std::string& path, const LabelImage& image) {
  const std::string bytes = inr_string(image);
  const bool gz = path.size() > 3 && lower_extension(path) == ".gz";
  write_file_atomic(path, gz ? gzip(bytes) : bytes);
}

}  // namespace vsdm
