// SHA-256 of a text, for the pages that identify a stored profile by its hash (the store keeps
// the profile's text but not its hash). Private to rig/app: the report and the certificate.
#pragma once

#include <string>
#include <string_view>

namespace rig::app {

// Lowercase hex, as sha256sum prints it; "-" if OpenSSL fails.
std::string sha256_hex(std::string_view bytes);

}  // namespace rig::app
