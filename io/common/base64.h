#pragma once
// Base64 (RFC 4648 section 4, standard alphabet, '=' padding), as VTK XML
// files carry inline binary data.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace vsdm {

/// The padded base64 encoding of n bytes at data (no line breaks).
std::string base64_encode(const void* data, std::size_t n);

/// Strict decoder: the length is a multiple of 4, only alphabet characters,
/// '=' only as the last one or two characters, and the unused bits before the
/// padding are zero (so every input has one encoding). Whitespace is not
/// skipped: callers trim it. std::nullopt for anything else.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace vsdm
