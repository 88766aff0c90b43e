// UTF-8 validation: text stored must be valid UTF-8, since JSON output of it
// (show --json, exports, rig serve's API) cannot represent anything else; rig serve refuses a
// request whose decoded path or query is not, before it reaches a route.
#pragma once

#include <string_view>

namespace rig::db {

// RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF.
bool valid_utf8(std::string_view text);

}  // namespace rig::db
