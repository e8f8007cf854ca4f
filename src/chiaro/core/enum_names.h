#pragma once
// Names for enumerations, written once beside the enum: the table a library parses from,
// prints with, and hands to a front end for its list of choices (the CLI's --help).
#include "chiaro/core/error.h"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro {

template <class E>
struct EnumName {
    E value;
    std::string_view name;
};

/// The names of a table, in its order.
template <class E>
std::vector<std::string> enumNames(std::span<const EnumName<E>> table) {
    std::vector<std::string> names;
    for (const auto& e : table) names.emplace_back(e.name);
    return names;
}

/// The value named `name`; ParameterError(`parameter`, "... (one of: …)") otherwise.
template <class E>
E parseEnum(std::span<const EnumName<E>> table, std::string_view name,
            const std::string& parameter) {
    for (const auto& e : table)
        if (e.name == name) return e.value;
    std::string list;
    for (const auto& e : table) list += (list.empty() ? "" : ", ") + std::string(e.name);
    throw ParameterError(parameter, fmt::format("'{}' is not one of: {}", name, list));
}

/// The name of `value` ("?" when the table lacks it).
template <class E>
std::string_view enumName(std::span<const EnumName<E>> table, E value) {
    for (const auto& e : table)
        if (e.value == value) return e.name;
    return "?";
}

} // namespace chiaro
