#pragma once
// PNG copies of the report's SVG figures (docs/study.md "Report"): the very SVG text rendered by librsvg into a
// cairo image surface of the SVG's own size in pixels, on white, and encoded by cairo's PNG writer. The one
// path from a figure's SVG to its PNG.
#include <string>

namespace aramis::study {

// The PNG bytes of `svg`. io::OutputError naming `file` (the PNG's name, for the message) when the SVG cannot be
// parsed, has no size (or one beyond 1 .. 16384 px), or cannot be rendered or encoded.
std::string svgToPng(const std::string& svg, const std::string& file);

}  // namespace aramis::study
