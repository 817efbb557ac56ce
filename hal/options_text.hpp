// RbpfOptions from text: `key=value` assignments (`testbed replay --set`, robot files), through the
// field table in slam/rbpf_options_fields.hpp, so every option (and its GMapping alias) is
// settable.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "slam/rbpf_options.hpp"

namespace testbed::hal {

/// Sets option `key` to `value` (int: decimal integer; double: decimal number; bool:
/// true/false/1/0). Returns false with `*error` naming the key when the key is unknown or the value
/// cannot be read as the option's type; `options` is unchanged then.
bool SetRbpfOption(const std::string& key, const std::string& value, slam::RbpfOptions* options,
                   std::string* error);

/// The option's own name for `key` ("alpha_trans_from_trans" for the GMapping alias "srr"; a
/// name for itself), or empty when no option has that key.
std::string CanonicalRbpfOptionName(const std::string& key);

/// Whether `keys` name one option twice, under two names (an alias and its option: which one would
/// win depends on the order): false with `*error` "keys 'A' and 'B' set the same option 'C'" and,
/// when `second` is given, `*second` = the index of B in `keys`.
bool CheckNoAliasConflict(const std::vector<std::string>& keys, std::string* error,
                          std::size_t* second = nullptr);

/// Applies "key=value" strings in order. `origin` (e.g. "--set") prefixes error messages. A key
/// given twice, or an option given under two names, is an error before anything is applied.
bool ApplyRbpfOptionAssignments(const std::vector<std::string>& assignments,
                                const std::string& origin, slam::RbpfOptions* options,
                                std::string* error);

/// Checks values no filter can run with (slam::RbpfOptionsError: particles < 1, resolution <= 0,
/// ...). Returns false with `*error` naming the first offending key.
bool ValidateRbpfOptions(const slam::RbpfOptions& options, std::string* error);

/// Every key SetRbpfOption accepts, in table order (for help texts and error messages).
std::vector<std::string> RbpfOptionKeys();

}  // namespace testbed::hal
