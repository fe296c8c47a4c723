#include "io/image/voxel_data.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "io/common/double_format.h"
#include "io/common/parse_error.h"

namespace vsdm {

std::size_t voxel_bytes(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8:
    case VoxelType::Int8: return 1;
    case VoxelType::UInt16:
    case VoxelType::Int16: return 2;
    case VoxelType::UInt32:
    case VoxelType::Int32:
    case VoxelType::Float32: return 4;
    case VoxelType::UInt64:
    case VoxelType::Int64:
    case VoxelType::Float64: return 8;
  }
  return 1;
}

const char* to_string(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int8: return "int8";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt32: return "uint32";
    case VoxelType::Int32: return "int32";
    case VoxelType::UInt64: return "uint64";
    case VoxelType::Int64: return "int64";
    case VoxelType::Float32: return "float32";
    case VoxelType::Float64: return "float64";
  }
  return "?";
}

std::string voxel_name(const LabelImage& img, std::size_t n) {
  const std::int64_t i = static_cast<std::int64_t>(n) % img.nx;
  const std::int64_t j = (static_cast<std::int64_t>(n) / img.nx) % img.ny;
  const std::int64_t k = static_cast<std::int64_t>(n) / (img.nx * img.ny);
  return "voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ")";
}

namespace {

template <typename Word>
Word load(const unsigned char* p, bool big_endian) {
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < sizeof(Word); ++i) u = (u << 8) | p[big_endian ? i : sizeof(Word) - 1 - i];
  Word w;
  if constexpr (sizeof(Word) == 8) {
    std::memcpy(&w, &u, 8);
  } else if constexpr (sizeof(Word) == 4) {
    const auto u32 = static_cast<std::uint32_t>(u);
    std::memcpy(&w, &u32, 4);
  } else if constexpr (sizeof(Word) == 2) {
    const auto u16 = static_cast<std::uint16_t>(u);
    std::memcpy(&w, &u16, 2);
  } else {
    const auto u8 = static_cast<std::uint8_t>(u);
    std::memcpy(&w, &u8, 1);
  }
  return w;
}

template <typename Word>
void convert(LabelImage& img, const unsigned char* data, bool big_endian, const VoxelScaling& s,
             const std::string& name, const std::string& type_text) {
  const std::size_t n = img.size();
  for (std::size_t v = 0; v < n; ++v) {
    const Word w = load<Word>(data + v * sizeof(Word), big_endian);
    if constexpr (std::numeric_limits<Word>::is_integer) {
      if (!s.active) {
        if constexpr (sizeof(Word) >= 4) {
          if (w > static_cast<Word>(std::numeric_limits<std::int32_t>::max()) ||
              (std::numeric_limits<Word>::is_signed && w < static_cast<Word>(std::numeric_limits<std::int32_t>::min())))
            throw ParseError(name, 0, voxel_name(img, v) + " holds " + std::to_string(w) + " (" + type_text +
                                          "), outside the int32 range of labels");
        }
        img.labels[v] = static_cast<std::int32_t>(w);
        continue;
      }
    }
    const double stored = static_cast<double>(w);
    const double x = s.active ? s.slope * stored + s.inter : stored;
    if (!(x >= -2147483648.0 && x <= 2147483647.0) || std::floor(x) != x) {
      const std::string scaled =
          s.active ? " scaled to " + format_double(x) + " (scl_slope " + format_double(s.slope) + ", scl_inter " +
                         format_double(s.inter) + ")"
                   : std::string();
      throw ParseError(name, 0, voxel_name(img, v) + " holds " + format_double(stored) + scaled +
                                    ": a label image needs whole-number labels in int32 range (" + type_text + ")");
    }
    img.labels[v] = static_cast<std::int32_t>(x);
  }
}

}  // namespace

void decode_voxels(LabelImage& img, const unsigned char* data, VoxelType type, bool big_endian,
                   const VoxelScaling& scaling, const std::string& name, const std::string& type_text) {
  img.labels.resize(img.size());
  switch (type) {
    case VoxelType::UInt8: return convert<std::uint8_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::Int8: return convert<std::int8_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::UInt16: return convert<std::uint16_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::Int16: return convert<std::int16_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::UInt32: return convert<std::uint32_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::Int32: return convert<std::int32_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::UInt64: return convert<std::uint64_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::Int64: return convert<std::int64_t>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::Float32: return convert<float>(img, data, big_endian, scaling, name, type_text);
    case VoxelType::Float64: return convert<double>(img, data, big_endian, scaling, name, type_text);
  }
}

}  // namespace vsdm
