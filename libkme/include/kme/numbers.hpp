// Locale-independent number parsing and lossless formatting.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace kme {

// parse a whole token as a finite or non-finite double ("1", "-0.25", "4.19617e-05", "+1.5");
// surrounding spaces are allowed, anything else is not; returns nullopt on failure. The rule is the
// executor's (kme/executor.hpp): nan and inf come back as such, a magnitude above the largest double
// as +-infinity (callers refuse both as not finite), one below the smallest as +-0.
std::optional<double> parse_double(std::string_view text);

// a whole number in [lo, hi] (no fraction, no exponent needed: "3", "3.0" and "3e0" are 3), or nullopt;
// never casts a double that does not fit
std::optional<long long> parse_integer(std::string_view text, long long lo, long long hi);

// true when parse_double's infinity came from digits (1e999) rather than a spelled "inf"
bool spells_too_large(std::string_view text);

// shortest text that reads back to exactly the same double ("0" for -0.0 too: no file says "-0")
std::string format_double(double value);

// fixed-point text with the given number of decimals ("-0.097" for 3), "-0" shown as "0"
std::string format_fixed(double value, int decimals);

// plain decimal text (no exponent) with the fewest decimals (1..12) that reads back exactly,
// or 12 decimals (error < 1e-12) when none does; what the original KME tools can read
std::string format_plain(double value);

// a short printable excerpt of untrusted text for error messages (escapes control bytes, cuts long text)
std::string excerpt(std::string_view text, std::size_t max_chars = 40);

}  // namespace kme
