#pragma once
// Small text helpers shared by the readers of every layer above io.
#include <string>
#include <string_view>

namespace aramis::io {

// s without its leading and trailing blanks (space, tab, CR, LF); empty when s is all blanks.
std::string trimmed(std::string_view s);

}  // namespace aramis::io
