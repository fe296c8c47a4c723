#pragma once
// The one sign type of the project. Predicates return a Sign, never a double
// whose sign the caller must interpret, and never a bool that loses the zero
// case.

namespace vsdm {

enum class Sign { Negative = -1, Zero = 0, Positive = 1 };

inline const char* to_string(Sign s) {
  switch (s) {
    case Sign::Negative: return "negative";
    case Sign::Zero: return "zero";
    case Sign::Positive: return "positive";
  }
  return "?";
}

inline Sign opposite(Sign s) { return static_cast<Sign>(-static_cast<int>(s)); }

}  // namespace vsdm
