#pragma once
/// Byte offsets of a text to 1-based line numbers, for parsers that report "file:line: …".
#include <algorithm>
#include <cstddef>
#include <string_view>
#include <vector>

namespace adas {

/// Built once per file; line_of() is a binary search.
class line_index {
public:
    explicit line_index(std::string_view text)
    {
        starts_.push_back(0);
        for (std::size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') starts_.push_back(i + 1);
    }
    /// The 1-based line holding byte `offset`; 0 for a negative (unknown) offset.
    int line_of(std::ptrdiff_t offset) const
    {
        if (offset < 0) return 0;
        auto it = std::upper_bound(starts_.begin(), starts_.end(), static_cast<std::size_t>(offset));
        return static_cast<int>(it - starts_.begin());
    }

private:
    std::vector<std::size_t> starts_;
};

} // namespace adas
