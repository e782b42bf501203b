#pragma once
// The first and last set pixel of one row of a mask: the fill's ends on that row, which the fill's
// enclosed returns, its frame's light and the pane map's outline are all read from.
#include <cstdint>

namespace glassfuse {

// Within [x0, x1) of `row`: first and last set pixel, and whether there is one. With none, first
// is x1 and last x1 - 1 (a loop from first to last runs over nothing).
inline bool mask_row_span(const uint8_t* row, int x0, int x1, int& first, int& last) {
  first = x0;
  last = x1 - 1;
  while (first <= last && row[first] == 0) ++first;
  while (last >= first && row[last] == 0) --last;
  return first <= last;
}

}  // namespace glassfuse
