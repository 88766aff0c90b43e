// toml++'s syntax errors in the words of the people who write rig files (profiles, truth files,
// procedures). toml++ says "Error while parsing key-value pair: cannot redefine existing integer
// 'retries'" or "Error while parsing value: could not determine value type"; a lab user should
// read "duplicate key 'retries': it is already set above" and "'fast' is not a value: text
// needs quotes ("fast"); numbers, true and false do not". Messages toml++ words plainly enough
// keep their substance; none keeps the "Error while parsing" jargon.
#pragma once

#include <string>
#include <string_view>

namespace rig::drivers {

// `description` is toml::parse_error::description(); `text` the document, and `line`, `column`
// (1-based) where toml++ stopped, used to quote the offending word.
std::string plain_toml_error(std::string_view description, std::string_view text, int line,
                             int column);

}  // namespace rig::drivers
