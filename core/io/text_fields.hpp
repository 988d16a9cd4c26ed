#pragma once
// Numbers and strings as the run's files write them. A value that is not a number (a
// histogram bin no phase has reached, a drift not yet measured) is an empty CSV field and a
// JSON null, never "nan" or "inf": JSON has no such values, and spreadsheets read them as
// text.
#include <string>

namespace millfire {

// `x` formatted with the fmt spec `format` (e.g. "{:.7g}"), or "" when it is not finite.
std::string csv_value(double x, const char* format = "{:.7g}");
// `x` formatted with `format`, or "null" when it is not finite.
std::string json_value(double x, const char* format = "{:.7g}");
// A JSON string literal of `text`, quoted and escaped.
std::string json_string(const std::string& text);

}  // namespace millfire
