// The one JSON writer (text/json.h): non-finite numbers are null, booleans are booleans, doubles
// read back to the same bits, keys keep their order, and the parser is strict.
#include "text/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

namespace qs::text {
namespace {

TEST(JsonWriter, NonFiniteNumbersAreNullAndBooleansAreBooleans) {
  const Json j = {{"nan", std::numeric_limits<double>::quiet_NaN()},
                  {"inf", std::numeric_limits<double>::infinity()},
                  {"minus_inf", -std::numeric_limits<double>::infinity()},
                  {"missing", json_or_null(std::optional<double>())},
                  {"given", json_or_null(std::optional<double>(0.5))},
                  {"yes", true},
                  {"no", false}};
  EXPECT_EQ(json_text(j),
            "{\n  \"nan\": null,\n  \"inf\": null,\n  \"minus_inf\": null,\n  \"missing\": null,\n"
            "  \"given\": 0.5,\n  \"yes\": true,\n  \"no\": false\n}\n");
}

TEST(JsonWriter, DoublesAndIntegersReadBackExactly) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           2.0000000000000013,
                           1.827863318759615e-05,
                           -0.0,
                           5e-324,
                           std::numeric_limits<double>::max(),
                           123456789.123456789};
  for (const double x : values) {
    const Json back = parse_json(json_text(Json(x)), "test");
    ASSERT_TRUE(back.is_number_float()) << x;
    const double y = back.get<double>();
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << json_text(Json(x));
  }
  const std::uint64_t seed = 18446744073709551615ULL;  // beyond a double's 53 bits
  EXPECT_EQ(json_text(Json(seed)), "18446744073709551615\n");
  EXPECT_EQ(parse_json(json_text(Json(seed)), "test").get<std::uint64_t>(), seed);
}

TEST(JsonWriter, KeepsKeyOrderAndEscapesStrings) {
  Json j;
  j["zeta"] = 1;
  j["alpha"] = "a \"quoted\" \\ path\nwith\ttabs";
  EXPECT_EQ(json_text(j),
            "{\n  \"zeta\": 1,\n  \"alpha\": \"a \\\"quoted\\\" \\\\ path\\nwith\\ttabs\"\n}\n");
  // A file name that is not UTF-8 still gives valid JSON.
  const std::string latin1 = "caf\xe9.toml";
  const std::string text = json_text(Json(latin1));
  EXPECT_NO_THROW(parse_json(text, "test"));
  EXPECT_EQ(parse_json(text, "test").get<std::string>(), "caf\xef\xbf\xbd.toml");
}

TEST(JsonParser, IsStrict) {
  for (const char* bad : {"{\"a\": NaN}", "{\"a\": nan}", "{\"a\": Infinity}", "{\"a\": -Infinity}",
                          "{\"a\": 1,}", "// comment\n{}", "{\"a\": 1} trailing", ""}) {
    EXPECT_THROW(parse_json(bad, "bad.json"), std::runtime_error) << bad;
  }
  try {
    parse_json("{\"a\": nan}", "bad.json");
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_json("{\"a\": [1, 2.5, null, true]}", "ok").dump(), "{\"a\":[1,2.5,null,true]}");
}

// A number beyond a double is out_of_range in nlohmann-json, not a parse_error: it is bad input
// too, reported with the file's name (found by fuzzing a sample folder's summary.json).
TEST(JsonParser, NumberBeyondADoubleIsAnInputError) {
  for (const char* bad : {"{\"a\": 1e999}", "{\"a\": -0.45542568549E2096}"}) {
    try {
      parse_json(bad, "summary.json");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("summary.json: not valid JSON"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(parse_json("{\"a\": 1e308}", "ok").at("a").get<double>(), 1e308);
}

}  // namespace
}  // namespace qs::text
