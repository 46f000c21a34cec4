#include "shaderlamps/core/check.h"

#include <gtest/gtest.h>

#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

TEST(Check, PassingCheckDoesNothing) {
  EXPECT_NO_THROW(SL_CHECK(1 + 1 == 2));
  EXPECT_NO_THROW(SL_CHECK_LT(1, 2));
}

TEST(Check, FailingCheckNamesExpressionValuesAndLocation) {
  const int width = 0;
  try {
    SL_CHECK_GT(width, 0);
    FAIL() << "expected CheckError";
  } catch (const CheckError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("width > 0"), std::string::npos) << what;
    EXPECT_NE(what.find("0 vs 0"), std::string::npos) << what;
    EXPECT_NE(what.find("check_test.cc:"), std::string::npos) << what;
  }
}

TEST(Check, MessageIsFormatted) {
  try {
    SL_CHECK_MSG(false, "need {} points", 6);
    FAIL();
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("need 6 points"), std::string::npos);
  }
}

TEST(InputError, LocationsReadAsOneLine) {
  EXPECT_STREQ(LineError("a.csv", 7, "bad").what(), "a.csv:7: bad");
  EXPECT_STREQ(JsonError("p.json", "/projectors/0/fx", "expected > 0").what(),
               "p.json: at /projectors/0/fx: expected > 0");
  EXPECT_STREQ(FileError("m.stl", "truncated").what(), "m.stl: truncated");
}

}  // namespace
}  // namespace shaderlamps
