// EXPECT_CONTAINS(text, part): GoogleTest without GoogleMock's HasSubstr, a substring check
// that prints both strings on failure.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace gibench::testing {

inline ::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << text << "\"\n  does not contain \"" << part << "\"";
}

}  // namespace gibench::testing

#define EXPECT_CONTAINS(text, part) EXPECT_TRUE(::gibench::testing::contains((text), (part)))
