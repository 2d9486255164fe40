// Diagnostic text and Result<T>: the formats users grep for, and that reading a missing value is
// an exception, not undefined behaviour.
#include "tangent/core/diagnostic.hpp"

#include <gtest/gtest.h>

#include <string>

namespace tangent {
namespace {

TEST(Diagnostic, FileLineColumnKeyMessage) {
  const Diagnostic d{"scene.yaml", 12, 7, "cameras[1].K", "expected 9 numbers"};
  EXPECT_EQ(d.str(), "scene.yaml:12:7: cameras[1].K: expected 9 numbers");
}

TEST(Diagnostic, UnknownPositionIsZeroAndNoKeyIsOmitted) {
  EXPECT_EQ((Diagnostic{"a.yaml", 0, 0, "", "cannot open file"}).str(), "a.yaml:0:0: cannot open file");
  EXPECT_EQ((Diagnostic{"", 3, 1, "x", "bad"}).str(), "<input>:3:1: x: bad");
}

TEST(Diagnostic, NotAboutAFileHasNoLocation) {
  EXPECT_EQ((Diagnostic{"", 0, 0, "", "solver did not converge"}).str(), "solver did not converge");
  EXPECT_EQ((Diagnostic{"", 0, 0, "views", "need 3"}).str(), "views: need 3");
}

TEST(Diagnostic, JoinIsOnePerLine) {
  const Diagnostics ds{{"a", 1, 2, "k", "m"}, {"b", 3, 4, "", "n"}};
  EXPECT_EQ(joinDiagnostics(ds), "a:1:2: k: m\nb:3:4: n");
  EXPECT_EQ(joinDiagnostics({}), "");
}

TEST(Result, HoldsValue) {
  Result<int> r(41);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(static_cast<bool>(r));
  EXPECT_EQ(r.value(), 41);
  *r += 1;
  EXPECT_EQ(*r, 42);
  EXPECT_TRUE(r.errors().empty());
  EXPECT_EQ(r.message(), "");
}

TEST(Result, HoldsErrors) {
  Result<std::string> r(Diagnostic{"f.yaml", 2, 3, "key", "wrong"});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().key, "key");
  EXPECT_EQ(r.message(), "f.yaml:2:3: key: wrong");
}

TEST(Result, ValueOnErrorThrowsWithTheDiagnostics) {
  Result<std::string> r(Diagnostics{{"f.yaml", 2, 3, "key", "wrong"}});
  try {
    (void)r.value();
    FAIL() << "value() on an error did not throw";
  } catch (const BadResultAccess& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml:2:3: key: wrong"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)*r, BadResultAccess);
  EXPECT_THROW((void)r->size(), BadResultAccess);
  EXPECT_THROW((void)std::move(r).value(), BadResultAccess);
  const Result<std::string>& c = r;
  EXPECT_THROW((void)c.value(), BadResultAccess);
}

TEST(Result, AnEmptyErrorListStillCountsAsAnError) {
  Result<int> r(Diagnostics{});
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 1u);
  EXPECT_THROW((void)r.value(), BadResultAccess);
}

}  // namespace
}  // namespace tangent
