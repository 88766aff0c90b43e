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

// For a terminal (every text renderer of rig/cli): stored text (labels, sensor, notes,
// operator, tags, reasons) as it is, except the control characters a terminal would act on,
// which are shown escaped: \r \n \t by name, other C0 bytes and DEL as \x1b-style hex, the
// C1 controls U+0080..U+009F (a CSI on some terminals) as \u009b. So a label cannot clear
// the screen, retitle the window, write the clipboard or overprint a line. JSON is exact.
std::string terminal_text(std::string_view text);
// Whether terminal_text(text) == text, without making the copy (a table of 10^6 rows).
bool terminal_safe(std::string_view text);

// A count and its noun, singular for exactly one: "1 step", "2 steps", "0 steps"; `plural`
// where adding "s" is wrong ("1 retry", "3 retries"). Every message that counts says it so.
std::string counted(long long n, std::string_view noun, std::string_view plural = {});

}  // namespace rig::app
