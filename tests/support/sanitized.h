// Whether this test program was built with AddressSanitizer (the sanitizer pass of scripts/test.sh), for the few
// tests that run a shorter version of themselves there.
#pragma once

namespace kickscope::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace kickscope::testing
