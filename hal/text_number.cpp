#include "hal/text_number.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace testbed::hal {
namespace {

// Where from_chars should start in `text`: after a leading '+', which from_chars refuses and C's
// strtod accepts; nullptr for empty text or two signs ("+-1" is not -1).
const char* NumberStart(std::string_view text) {
  if (text.empty()) return nullptr;
  const char* begin = text.data();
  if (*begin == '+' && ++begin != text.data() + text.size() && *begin == '-') return nullptr;
  return begin;
}

}  // namespace

bool ParseFiniteDouble(std::string_view text, double* out) {
  const char* begin = NumberStart(text);
  if (!begin) return false;
  const char* end = text.data() + text.size();
  double value = 0.0;
  const auto result = std::from_chars(begin, end, value, std::chars_format::general);
  if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) return false;
  *out = value;
  return true;
}

bool ParseInt(std::string_view text, long long* out) {
  const char* begin = NumberStart(text);
  if (!begin) return false;
  const char* end = text.data() + text.size();
  long long value = 0;
  const auto result = std::from_chars(begin, end, value);
  if (result.ec != std::errc() || result.ptr != end) return false;
  *out = value;
  return true;
}

bool ParseUint64(std::string_view text, unsigned long long* out) {
  const char* begin = NumberStart(text);
  const char* end = text.data() + text.size();
  if (!begin || begin == end || *begin == '-') return false;
  unsigned long long value = 0;
  const auto result = std::from_chars(begin, end, value);
  if (result.ec != std::errc() || result.ptr != end) return false;
  *out = value;
  return true;
}

bool ParseInt32(std::string_view text, int* out) {
  long long v = 0;
  if (!ParseInt(text, &v) || v < -2147483647LL || v > 2147483647LL) return false;
  *out = static_cast<int>(v);
  return true;
}

bool ParseBool(std::string_view text, bool* out) {
  if (text == "true" || text == "1") {
    *out = true;
  } else if (text == "false" || text == "0") {
    *out = false;
  } else {
    return false;
  }
  return true;
}

bool ParseSecondsToNs(std::string_view text, std::int64_t* ns) {
  double as_double = 0.0;
  if (!ParseFiniteDouble(text, &as_double)) return false;
  constexpr double kLimit = 9.2e9;  // seconds: int64 nanoseconds overflow at ~9.22e9 s
  if (std::fabs(as_double) > kLimit) return false;
  if (text.find_first_of("eE") != std::string_view::npos) {
    *ns = static_cast<std::int64_t>(std::llround(as_double * 1e9));
    return true;
  }
  // Plain decimal: integer arithmetic so that 1134864629.895182 s is exactly ...895182000 ns.
  bool negative = false;
  std::size_t i = 0;
  if (text[i] == '+' || text[i] == '-') negative = text[i++] == '-';
  std::int64_t whole = 0, frac = 0;
  int frac_digits = 0;
  bool round_up = false;
  for (; i < text.size() && text[i] != '.'; ++i) whole = whole * 10 + (text[i] - '0');
  if (i < text.size()) ++i;  // the '.'
  for (; i < text.size(); ++i) {
    if (frac_digits < 9) {
      frac = frac * 10 + (text[i] - '0');
      ++frac_digits;
    } else if (frac_digits == 9) {
      round_up = text[i] >= '5';
      ++frac_digits;
    }
  }
  for (; frac_digits < 9; ++frac_digits) frac *= 10;
  std::int64_t value = whole * 1000000000LL + frac + (round_up ? 1 : 0);
  *ns = negative ? -value : value;
  return true;
}

std::string FormatNsAsSeconds(std::int64_t ns) {
  const bool negative = ns < 0;
  // Work on the magnitude as unsigned so that INT64_MIN does not overflow.
  const std::uint64_t magnitude =
      negative ? static_cast<std::uint64_t>(-(ns + 1)) + 1 : static_cast<std::uint64_t>(ns);
  std::string frac = std::to_string(magnitude % 1000000000ULL);
  frac.insert(0, 9 - frac.size(), '0');
  while (frac.size() > 1 && frac.back() == '0') frac.pop_back();
  return (negative ? "-" : "") + std::to_string(magnitude / 1000000000ULL) + "." + frac;
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string FormatFloat(float value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace testbed::hal
