#include "rig/app/common/html.h"

#include "rig/plot/svg.h"

namespace rig::app {

// One escaping for the SVG figures and the pages around them.
std::string html_escape(std::string_view text) { return plot::escape_xml(text); }

}  // namespace rig::app
