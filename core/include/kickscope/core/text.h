// Small text helpers shared by the report (HTML) and the regression runner (JUnit XML).
#pragma once

#include <string>
#include <string_view>

namespace kickscope {

/// Escapes &, <, > and " for HTML and XML text and attribute values.
std::string escape_markup(std::string_view s);

}  // namespace kickscope
