// Text placed in XML or SVG (character data and attribute values): the five
// characters that would end or change the markup are written as entities.
// Scene names, track ids and labels come from input files, so every writer
// of XML/SVG passes such text through here.
//
//   out << "<title>" << XmlEscaped(track_id) << "</title>";
#pragma once

#include <string>
#include <string_view>

namespace ssli::io {

// & < > " ' -> &amp; &lt; &gt; &quot; &apos;, everything else unchanged.
void AppendXmlEscaped(std::string_view text, std::string* out);
std::string XmlEscaped(std::string_view text);

}  // namespace ssli::io
