// SHA-256 of a byte string (private to db/): records which file an import came from.
#pragma once

#include <string>
#include <string_view>

namespace rig::db {

// Lowercase hex, as printed by sha256sum.
std::string sha256_hex(std::string_view bytes);

}  // namespace rig::db
