// Small text helpers: printf-style formatting into a string (every number the program prints or writes as text),
// and the markup escape of the HTML report and the JUnit XML.
#pragma once

#include <string>
#include <string_view>

namespace kickscope {

/// printf-style formatting into a std::string of any length (vsnprintf; the C locale, which kickscope never
/// changes). GCC checks a literal `format` against the arguments as it checks printf's.
std::string format_text(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// Escapes &, <, > and " for HTML and XML text and attribute values.
std::string escape_markup(std::string_view s);

}  // namespace kickscope
