// Locale-independent number parsing and lossless formatting.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace kme {

// parse a whole token as a finite or non-finite double ("1", "-0.25", "4.19617e-05", "+1.5");
// surrounding spaces are allowed, anything else is not; returns nullopt on failure
std::optional<double> parse_double(std::string_view text);

// shortest text that reads back to exactly the same double
std::string format_double(double value);

// fixed-point text with the given number of decimals ("-0.097" for 3), "-0" shown as "0"
std::string format_fixed(double value, int decimals);

// plain decimal text (no exponent) with the fewest decimals (1..12) that reads back exactly,
// or 12 decimals (error < 1e-12) when none does; what the original KME tools can read
std::string format_plain(double value);

// a short printable excerpt of untrusted text for error messages (escapes control bytes, cuts long text)
std::string excerpt(std::string_view text, std::size_t max_chars = 40);

}  // namespace kme
