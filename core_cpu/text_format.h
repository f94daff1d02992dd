#pragma once
// How numbers and counts read in messages, one place for all of them: "1 job", "3 jobs",
// "space = 1.5", "1e-07" (not "1 jobs", "1.500000" or "0.000000").
#include <cstddef>
#include <string>
#include <string_view>

namespace facemote {

// `count` and `noun`, plural unless count is 1: countText(1, "job") is "1 job", (2, "clip")
// "2 clips"; `plural` replaces the default noun + "s" ("entries").
std::string countText(std::size_t count, std::string_view noun, std::string_view plural = {});
// A number in the fewest characters that keep `digits` significant digits (%g): 1.5, 1024,
// 1e-07, 3.4e+38; never "-0".
std::string numberText(double value, int digits = 6);
// `text` in single quotes, as options' messages show what was given: '0:1:x'.
std::string singleQuoted(std::string_view text);

}  // namespace facemote
