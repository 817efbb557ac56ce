// Numbers in text files (CARMEN logs, trajectories): strict parsing and exact, shortest formatting.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace testbed::hal {

/// Parses the whole of `text` as a decimal floating-point number ("1.5", "-2e-3", "inf" is
/// rejected). Returns false on anything else (empty, trailing characters, out of range, not
/// finite).
bool ParseFiniteDouble(std::string_view text, double* out);

/// Parses the whole of `text` as a decimal integer. Returns false on anything else.
bool ParseInt(std::string_view text, long long* out);

/// Parses the whole of `text` as a decimal integer in [0, 2^64 - 1] (seeds). False on anything
/// else.
bool ParseUint64(std::string_view text, unsigned long long* out);

/// ParseInt into an int: also false outside [-2147483647, 2147483647].
bool ParseInt32(std::string_view text, int* out);

/// Parses the whole of `text` as a bool: "true" or "1", "false" or "0" (the one bool grammar of
/// robot files, `sim:` sections, scenarios and `--set`). Returns false on anything else.
bool ParseBool(std::string_view text, bool* out);

/// Parses a time in seconds ("1134864629.895182", "21.0199", "1.13486e+09") into integer
/// nanoseconds. Plain decimals are converted exactly (digits beyond the ninth decimal are rounded);
/// exponent forms go through a double. Returns false on a malformed or out-of-range value.
bool ParseSecondsToNs(std::string_view text, std::int64_t* ns);

/// Formats nanoseconds as seconds with the fewest decimals that keep it exact ("21.0199", "3.0").
std::string FormatNsAsSeconds(std::int64_t ns);

/// Shortest text that reads back as the same double / float (std::to_chars).
std::string FormatDouble(double value);
std::string FormatFloat(float value);

}  // namespace testbed::hal
