// One function per output format for any text a user gave (a sensor serial, notes, labels):
// generated files are escaped by construction, never by the caller's care (STYLE.md, 13).
#pragma once

#include <string>
#include <string_view>

namespace rig::app {

// Inside a C block comment: printable ASCII as it is, except that "*/" and "/*" are broken
// up; every other byte (newlines, controls, non-ASCII) as \xHH. The result cannot end the
// comment or start a preprocessor line.
std::string c_comment_text(std::string_view text);

}  // namespace rig::app
