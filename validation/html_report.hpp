// A self-contained HTML page from a report's markdown (report.md, diagnosis.md): headings, lists,
// tables, code and emphasis, with every image `![title](name.svg|png)` replaced by the SVG of that
// name read from the report's folder, inline, so that the one file can be mailed and read in a
// browser. An image whose SVG is missing is named in its place.
#pragma once
#include <string>

namespace pumpsim {

std::string markdown_to_html(const std::string& markdown, const std::string& title, const std::string& folder);

}  // namespace pumpsim
