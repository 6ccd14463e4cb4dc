// Regression cases as folders (STYLE practice 11): every tests/regression/<case>/ holds a
// scene.json and an expected.json; each is drawn through `inkmat render` and every statistic
// that expected.json lists is compared with its tolerance. Adding a case needs no C++: see
// tests/regression/README.md. INKMAT_REGRESSION_UPDATE=1 rewrites the expected values from this
// build's output (tests/regression/refresh.sh), keeping the tolerances.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/json_reader.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kCasesDir = INKMAT_REGRESSION_CASES;

bool updating() { return std::getenv("INKMAT_REGRESSION_UPDATE") != nullptr; }

struct ExpectedStat {
  std::string name;
  std::optional<double> value;  // empty only in update mode (a new statistic to fill in)
  double tolerance = 0;
  bool relative = false;
};
struct Expected {
  std::vector<std::string> args;
  std::vector<ExpectedStat> stats;
};

/// Reads expected.json; InputError naming the file and the JSON path when it is missing or
/// malformed. `allow_missing_values`: a statistic's "value" may be absent or null (update mode).
Expected read_expected(const std::string& path, bool allow_missing_values) {
  if (!fs::exists(path))
    throw InputError(path, "", "missing: every regression case needs an expected.json (tests/regression/README.md)");
  const json doc = parse_json_file(path);
  const JsonNode root(doc, path, "");
  root.require_object();
  Expected e;
  root.has("description");  // free text for people, not read
  if (const auto args = root.get("args"))
    for (const JsonNode& a : args->elements()) e.args.push_back(a.as_string());
  const JsonNode stats = root.at("stats");
  stats.require_object();
  if (stats.raw().empty()) stats.fail("expected at least one statistic");
  for (const auto& item : stats.raw().items()) {
    const JsonNode s = stats.at(item.key());
    s.require_object();
    ExpectedStat st;
    st.name = item.key();
    const std::optional<JsonNode> value = s.get("value");
    if (value && !value->raw().is_null()) st.value = value->as_number();
    else if (!allow_missing_values) s.fail("missing required key 'value' (a number; refresh.sh fills it in)");
    const std::optional<JsonNode> rel = s.get("rel_tol"), abs = s.get("abs_tol");
    if (rel.has_value() == abs.has_value()) s.fail("expected exactly one of 'rel_tol' or 'abs_tol'");
    st.relative = rel.has_value();
    st.tolerance = (rel ? *rel : *abs).as_number(NumberRange::non_negative());
    s.finish();
    e.stats.push_back(st);
  }
  root.finish();
  return e;
}

/// What a drawing measures: every number (and boolean, as 0 or 1) of NAME.settings.json's
/// `stats`, and `mean_darkness`, the mean of 1 - the PNG's value over the whole drawing.
std::map<std::string, double> measure(const std::string& settings_path, const std::string& png_path) {
  std::map<std::string, double> m;
  const json settings = json::parse(testing::read_text(settings_path));
  for (const auto& item : settings.at("stats").items()) {
    if (item.value().is_boolean()) m[item.key()] = item.value().get<bool>() ? 1 : 0;
    else if (item.value().is_number()) m[item.key()] = item.value().get<double>();
  }
  const Image png = read_image(png_path);
  double darkness = 0;
  for (int y = 0; y < png.height(); ++y)
    for (int x = 0; x < png.width(); ++x) darkness += 1.0 - static_cast<double>(png.at(x, y, 0));
  m["mean_darkness"] = darkness / static_cast<double>(png.pixel_count());
  return m;
}

/// "value ± tolerance" for messages.
std::string describe(const ExpectedStat& s) {
  std::ostringstream o;
  o << *s.value << " ± " << (s.relative ? s.tolerance * std::fabs(*s.value) : s.tolerance);
  if (s.relative) o << " (rel_tol " << s.tolerance << ")";
  else o << " (abs_tol " << s.tolerance << ")";
  return o.str();
}

/// Six significant digits: enough for any tolerance, short enough to read in a diff.
double rounded(double v) {
  if (v == 0 || !std::isfinite(v)) return v;
  const double scale = std::pow(10.0, 5 - std::floor(std::log10(std::fabs(v))));
  return std::round(v * scale) / scale;
}

void write_expected_values(const std::string& path, const std::map<std::string, double>& got) {
  json doc = json::parse(testing::read_text(path));
  for (auto& item : doc.at("stats").items()) {
    const double v = rounded(got.at(item.key()));
    if (v == std::floor(v) && std::fabs(v) < 1e15) item.value()["value"] = static_cast<long long>(v);  // counts stay integers
    else item.value()["value"] = v;
  }
  write_text_atomically(path, doc.dump(2) + "\n");
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& d : fs::directory_iterator(kCasesDir, ec))
    if (d.is_directory()) names.push_back(d.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

class Regression : public ::testing::TestWithParam<std::string> {};

TEST_P(Regression, StatisticsWithinTolerance) {
  const fs::path dir = kCasesDir / GetParam();
  const std::string scene = (dir / "scene.json").string(), expected_path = (dir / "expected.json").string();
  ASSERT_TRUE(fs::exists(scene)) << "case " << GetParam() << ": " << scene << " is missing";
  Expected expected;
  try {
    expected = read_expected(expected_path, updating());
  } catch (const InputError& e) {
    FAIL() << "case " << GetParam() << ": " << e.what();
  }
  testing::TempDir out;
  std::string args = "render -q " + quoted(scene) + " -o " + quoted(out.file("out.svg")) + " --png " + quoted(out.file("out.png"));
  for (const std::string& a : expected.args) args.append(" ").append(quoted(a));
  const testing::CommandResult r = testing::run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << "case " << GetParam() << ": inkmat " << args << "\n" << r.output;
  const std::map<std::string, double> got = measure(out.file("out.settings.json"), out.file("out.png"));

  std::vector<std::string> known;
  for (const auto& [name, value] : got) known.push_back(name);
  for (const ExpectedStat& s : expected.stats) {
    const auto it = got.find(s.name);
    if (it == got.end()) {
      const std::string near = closest_match(s.name, known);
      ADD_FAILURE() << "case " << GetParam() << ": " << expected_path << ": stats." << s.name << ": unknown statistic"
                    << (near.empty() ? "" : " (did you mean '" + near + "'?)") << "; known: " << ::testing::PrintToString(known);
      continue;
    }
    if (updating()) continue;
    const double limit = s.relative ? s.tolerance * std::fabs(*s.value) : s.tolerance;
    EXPECT_LE(std::fabs(it->second - *s.value), limit)
        << "case " << GetParam() << ", statistic " << s.name << ": expected " << describe(s) << ", got " << it->second;
  }
  if (updating() && !HasFailure()) {
    write_expected_values(expected_path, got);
    std::cout << "[ update ] " << expected_path << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Regression, ::testing::ValuesIn(case_names()),
                         [](const ::testing::TestParamInfo<std::string>& case_info) {
                           std::string name = case_info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(RegressionCases, TheFolderHoldsCases) { EXPECT_GE(case_names().size(), 4u) << kCasesDir; }

// ---- expected.json's own errors: the runner fails with the file and the JSON path ----------

class ExpectedFile : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string path() const { return dir.file("expected.json"); }
  void expect_rejected(const std::string& text, const std::string& where, const std::string& fragment) {
    testing::write_text(path(), text);
    try {
      read_expected(path(), false);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path()) << e.what();
      EXPECT_EQ(e.where(), where) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
};

TEST_F(ExpectedFile, ReadsValuesTolerancesAndArgs) {
  testing::write_text(path(), R"({"args": ["--seed", "3"], "stats": {"tone_marks": {"value": 120, "rel_tol": 0.1},
                                  "mean_darkness": {"value": 0.25, "abs_tol": 0.02}}})");
  const Expected e = read_expected(path(), false);
  EXPECT_EQ(e.args, (std::vector<std::string>{"--seed", "3"}));
  ASSERT_EQ(e.stats.size(), 2u);
  EXPECT_EQ(e.stats[0].name, "mean_darkness");  // nlohmann orders keys
  EXPECT_FALSE(e.stats[0].relative);
  EXPECT_DOUBLE_EQ(e.stats[0].tolerance, 0.02);
  EXPECT_TRUE(e.stats[1].relative);
  EXPECT_DOUBLE_EQ(*e.stats[1].value, 120);
}

TEST_F(ExpectedFile, Missing) {
  try {
    read_expected(path(), false);
    ADD_FAILURE() << "a missing expected.json was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path());
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

TEST_F(ExpectedFile, MalformedJson) { expect_rejected("{\"stats\": {", "line 1, column 12", "malformed JSON"); }
TEST_F(ExpectedFile, NoStats) { expect_rejected("{}", "(top level)", "missing required key 'stats'"); }
TEST_F(ExpectedFile, EmptyStats) { expect_rejected(R"({"stats": {}})", "stats", "at least one statistic"); }
TEST_F(ExpectedFile, NoTolerance) {
  expect_rejected(R"({"stats": {"tone_marks": {"value": 3}}})", "stats.tone_marks", "exactly one of 'rel_tol' or 'abs_tol'");
}
TEST_F(ExpectedFile, BothTolerances) {
  expect_rejected(R"({"stats": {"tone_marks": {"value": 3, "rel_tol": 0.1, "abs_tol": 1}}})", "stats.tone_marks",
                  "exactly one of");
}
TEST_F(ExpectedFile, NegativeTolerance) {
  expect_rejected(R"({"stats": {"tone_marks": {"value": 3, "abs_tol": -1}}})", "stats.tone_marks.abs_tol",
                  "expected a non-negative number");
}
TEST_F(ExpectedFile, ValueNotANumber) {
  expect_rejected(R"({"stats": {"tone_marks": {"value": "many", "abs_tol": 1}}})", "stats.tone_marks.value", "number");
}
TEST_F(ExpectedFile, MissingValue) {
  expect_rejected(R"({"stats": {"tone_marks": {"abs_tol": 1}}})", "stats.tone_marks", "'value'");
}
TEST_F(ExpectedFile, MisspeltKey) {
  expect_rejected(R"({"stats": {"tone_marks": {"value": 3, "abs_tol": 1}}, "arg": []})", "(top level)", "unknown key 'arg'");
}

}  // namespace
}  // namespace inkmat
