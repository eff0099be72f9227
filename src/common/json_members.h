#pragma once
// The members of a JSON object text, each handed over as soon as its value is read,
// without building the object itself: a reader that takes a few members of a large
// object moves each value where it belongs instead of copying it out of a document.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace proofline {

/// Parses `text` with nlohmann's SAX parser; for each member of the one object it
/// holds, calls member(key, value) once the value is complete (each value built as
/// nlohmann::json::parse builds it). True when the text was exactly one object, no
/// key appeared twice and every call returned true; false otherwise (the text is not
/// JSON, not an object, has trailing text or a repeated key, or `member` said stop),
/// and then the members already handed over say nothing.
bool for_each_member(
    std::string_view text,
    const std::function<bool(const std::string& key, nlohmann::json&& value)>& member);

}  // namespace proofline
