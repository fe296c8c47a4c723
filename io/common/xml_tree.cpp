#include "io/common/xml_tree.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include <expat.h>

#include "io/common/parse_error.h"

namespace vsdm {

const std::string* XmlElement::attribute(std::string_view key) const {
  for (const auto& kv : attributes)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

namespace {

struct ParserDeleter {
  void operator()(XML_ParserStruct* p) const { XML_ParserFree(p); }
};

struct Builder {
  XML_Parser parser = nullptr;
  XmlTree tree;
  std::vector<int> open;  // indices of the open elements
  std::string_view stop_at;
  std::size_t max_elements = 0;
  std::string error;      // why a handler stopped the parser
  std::size_t error_line = 0;

  void fail(std::string why) {
    error = std::move(why);
    error_line = static_cast<std::size_t>(XML_GetCurrentLineNumber(parser));
    XML_StopParser(parser, XML_FALSE);
  }
};

void XMLCALL on_start(void* data, const XML_Char* name, const XML_Char** atts) {
  auto* b = static_cast<Builder*>(data);
  if (b->tree.elements.size() >= b->max_elements) {
    b->fail("expected at most " + std::to_string(b->max_elements) + " XML elements, found more");
    return;
  }
  XmlElement e;
  e.name = name;
  for (const XML_Char** a = atts; *a != nullptr; a += 2) e.attributes.emplace_back(a[0], a[1]);
  e.line = static_cast<std::size_t>(XML_GetCurrentLineNumber(b->parser));
  e.byte = static_cast<std::size_t>(XML_GetCurrentByteIndex(b->parser));
  const int index = static_cast<int>(b->tree.elements.size());
  if (!b->open.empty()) {
    e.parent = b->open.back();
    b->tree.elements[static_cast<std::size_t>(e.parent)].children.push_back(index);
  }
  b->tree.elements.push_back(std::move(e));
  b->open.push_back(index);
  if (!b->stop_at.empty() && b->stop_at == name) {
    b->tree.stopped_at = index;
    b->tree.stop_byte = static_cast<std::size_t>(XML_GetCurrentByteIndex(b->parser)) +
                        static_cast<std::size_t>(XML_GetCurrentByteCount(b->parser));
    XML_StopParser(b->parser, XML_FALSE);
  }
}

void XMLCALL on_end(void* data, const XML_Char*) {
  auto* b = static_cast<Builder*>(data);
  b->open.pop_back();
}

void XMLCALL on_text(void* data, const XML_Char* s, int len) {
  auto* b = static_cast<Builder*>(data);
  if (!b->open.empty()) b->tree.elements[static_cast<std::size_t>(b->open.back())].text.append(s, static_cast<std::size_t>(len));
}

void XMLCALL on_doctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) {
  static_cast<Builder*>(data)->fail("expected no document type declaration (VTK files have none), found <!DOCTYPE");
}

}  // namespace

XmlTree parse_xml(std::string_view bytes, const std::string& source, std::string_view stop_at,
                  std::size_t max_elements) {
  std::unique_ptr<XML_ParserStruct, ParserDeleter> parser(XML_ParserCreate(nullptr));
  if (!parser) throw std::bad_alloc();
  Builder b;
  b.parser = parser.get();
  b.stop_at = stop_at;
  b.max_elements = max_elements;
  XML_SetUserData(b.parser, &b);
  XML_SetElementHandler(b.parser, on_start, on_end);
  XML_SetCharacterDataHandler(b.parser, on_text);
  XML_SetStartDoctypeDeclHandler(b.parser, on_doctype);

  // XML_Parse takes an int length: feed large buffers in pieces.
  constexpr std::size_t kChunk = std::size_t(1) << 30;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t n = std::min(kChunk, bytes.size() - pos);
    const bool last = pos + n == bytes.size();
    const XML_Status st = XML_Parse(b.parser, bytes.data() + pos, static_cast<int>(n), last ? XML_TRUE : XML_FALSE);
    if (st != XML_STATUS_OK) {
      if (!b.error.empty()) throw ParseError(source, b.error_line, b.error);
      if (b.tree.stopped_at >= 0) return std::move(b.tree);
      const XML_Error code = XML_GetErrorCode(b.parser);
      const auto line = static_cast<std::size_t>(XML_GetCurrentLineNumber(b.parser));
      const auto column = static_cast<std::size_t>(XML_GetCurrentColumnNumber(b.parser));
      throw ParseError(source, line,
                       std::string("expected well-formed XML, found ") + XML_ErrorString(code) + " (column " +
                           std::to_string(column + 1) + ")");
    }
    pos += n;
    if (last) break;
  }
  if (b.tree.elements.empty()) throw ParseError(source, 1, "expected an XML document, found no element");
  return std::move(b.tree);
}

}  // namespace vsdm
