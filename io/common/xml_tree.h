#pragma once
// A small XML tree over a byte buffer, parsed with expat (Debian's
// libexpat), for the VTK XML formats. Elements keep their attributes, the
// text directly inside them and the line of their start tag, so readers can
// say "file:line: ...".
//
// Parsing can stop right after the start tag of a given element: a VTK
// file's <AppendedData encoding="raw"> holds raw bytes, which are not XML,
// after its start tag (VTK's own parser stops there too). Document type
// declarations are refused (VTK files have none; refusing them keeps entity
// expansion out).

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vsdm {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;            ///< character data directly inside (entities decoded)
  std::size_t line = 0;        ///< line of the start tag (1-based)
  std::size_t byte = 0;        ///< offset of the start tag in the buffer
  int parent = -1;             ///< index in XmlTree::elements, -1 for the root
  std::vector<int> children;   ///< indices in XmlTree::elements, in document order

  /// The attribute's value, or nullptr when the element has none.
  const std::string* attribute(std::string_view key) const;
};

struct XmlTree {
  std::vector<XmlElement> elements;  ///< elements[0] is the root
  /// When parsing stopped at the element named by stop_at: its index, and
  /// the offset just after its start tag's '>'. Otherwise -1 and 0.
  int stopped_at = -1;
  std::size_t stop_byte = 0;
};

/// Parses bytes as XML. ParseError(source, line, ...) for anything that is
/// not well-formed, a document type declaration, or more than max_elements
/// elements.
XmlTree parse_xml(std::string_view bytes, const std::string& source, std::string_view stop_at = {},
                  std::size_t max_elements = 1000000);

}  // namespace vsdm
