// `xfeat match IMG1 IMG2` as a user runs it: on the graffiti golden pair the printed matches are
// the reference pipeline's mutual nearest neighbours (count within 1%), the json form carries
// the same matches, a similarity threshold removes some, and bad input is a clear error.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "platform/io/npy.h"
#include "tests/support/run_command.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

using ::xfeat::testing::make_temp_dir;
using ::xfeat::testing::run_command;
using Match = std::array<double, 4>;  // x0 y0 x1 y1

const std::string kXfeat = XFEAT_CLI_PATH;
constexpr double kGoldenWidth = 480, kGoldenHeight = 360;  // the golden .pgm inputs

// Parses `x0 y0 x1 y1` lines; false (with the line) on anything else.
bool parse_txt(const std::string& text, std::vector<Match>* out, std::string* bad_line) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    Match m;
    std::string extra;
    if (!(fields >> m[0] >> m[1] >> m[2] >> m[3]) || (fields >> extra)) {
      *bad_line = line;
      return false;
    }
    out->push_back(m);
  }
  return true;
}

// Reads {"count": N, "matches": [[x0, y0, x1, y1], ...]} (the shape the command prints; a
// strict little reader, so a malformed document fails the test).
bool parse_json(const std::string& text, long* count, std::vector<Match>* out, std::string* error) {
  const char* p = text.c_str();
  auto skip = [&] { while (*p == ' ' || *p == '\n') ++p; };
  auto expect = [&](const char* token) {
    skip();
    const size_t n = std::char_traits<char>::length(token);
    if (text.compare(p - text.c_str(), n, token) != 0) return false;
    p += n;
    return true;
  };
  auto number = [&](double* v) {
    skip();
    char* end = nullptr;
    *v = std::strtod(p, &end);
    if (end == p) return false;
    p = end;
    return true;
  };
  double c = 0;
  if (!expect("{") || !expect("\"count\"") || !expect(":") || !number(&c) || !expect(",") ||
      !expect("\"matches\"") || !expect(":") || !expect("[")) {
    *error = "bad head near byte " + std::to_string(p - text.c_str());
    return false;
  }
  *count = static_cast<long>(c);
  skip();
  if (*p != ']') {
    do {
      Match m;
      if (!expect("[") || !number(&m[0]) || !expect(",") || !number(&m[1]) || !expect(",") || !number(&m[2]) ||
          !expect(",") || !number(&m[3]) || !expect("]")) {
        *error = "bad match near byte " + std::to_string(p - text.c_str());
        return false;
      }
      out->push_back(m);
    } while (expect(","));
  }
  if (!expect("]") || !expect("}")) {
    *error = "bad tail near byte " + std::to_string(p - text.c_str());
    return false;
  }
  skip();
  if (*p != '\0') {
    *error = "trailing bytes";
    return false;
  }
  return true;
}

std::string pair_args(const std::string& a, const std::string& b) { return " " + a + " " + b; }

TEST(MatchCli, HelpDescribesEveryOption) {
  const auto r = run_command(kXfeat + " match --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("usage: xfeat match"), std::string::npos) << r.out;
  for (const char* option : {"--top-k", "--min-cossim", "--format"}) EXPECT_NE(r.out.find(option), std::string::npos);
}

TEST(MatchCli, GraffitiMatchesAreTheGoldenMutualNearestNeighbours) {
  XFEAT_REQUIRE_SHARED(a, "golden/graffiti_1.pgm");
  XFEAT_REQUIRE_SHARED(b, "golden/graffiti_2.pgm");
  XFEAT_REQUIRE_SHARED(golden, "golden/graffiti_1__graffiti_2/mnn_matches.npy");
  io::NpyArray mnn;
  ASSERT_TRUE(io::read_npy(golden, &mnn).is_ok());
  ASSERT_EQ(mnn.shape.size(), 2u);
  ASSERT_EQ(mnn.shape[1], 2);
  const double expected = static_cast<double>(mnn.shape[0]);

  const auto txt = run_command(kXfeat + " match" + pair_args(a, b));
  ASSERT_EQ(txt.exit_code, 0) << txt.err;
  std::vector<Match> lines;
  std::string bad;
  ASSERT_TRUE(parse_txt(txt.out, &lines, &bad)) << "not `x0 y0 x1 y1`: '" << bad << "'";
  EXPECT_NEAR(static_cast<double>(lines.size()), expected, 0.01 * expected)
      << "golden has " << mnn.shape[0] << " MNN matches";
  for (const Match& m : lines) {
    ASSERT_TRUE(m[0] >= 0 && m[0] < kGoldenWidth && m[2] >= 0 && m[2] < kGoldenWidth) << m[0] << " " << m[2];
    ASSERT_TRUE(m[1] >= 0 && m[1] < kGoldenHeight && m[3] >= 0 && m[3] < kGoldenHeight) << m[1] << " " << m[3];
  }

  const auto json = run_command(kXfeat + " match" + pair_args(a, b) + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  long count = -1;
  std::vector<Match> entries;
  std::string error;
  ASSERT_TRUE(parse_json(json.out, &count, &entries, &error)) << error << ": " << json.out.substr(0, 200);
  EXPECT_EQ(count, static_cast<long>(entries.size())) << "count is the number of entries";
  EXPECT_EQ(entries, lines) << "json and txt carry the same matches, in the same order";

  const auto strict = run_command(kXfeat + " match" + pair_args(a, b) + " --min-cossim 0.82");
  ASSERT_EQ(strict.exit_code, 0) << strict.err;
  std::vector<Match> kept;
  ASSERT_TRUE(parse_txt(strict.out, &kept, &bad)) << bad;
  EXPECT_LT(kept.size(), lines.size()) << "a similarity threshold removes matches";
  EXPECT_GT(kept.size(), lines.size() / 10) << "but not nearly all of them";
}

TEST(MatchCli, BadInputIsAClearError) {
  const std::string dir = make_temp_dir("match_bad");
  const std::string fake = dir + "/fake.png";
  ASSERT_EQ(run_command("printf 'not an image' > " + fake).exit_code, 0);
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {" " + fake, "two images"},
      {pair_args(fake, fake) + " --format xml", "'xml'"},
      {pair_args(fake, dir + "/missing.pgm"), fake},
      {" --top-k 0" + pair_args(fake, fake), "--top-k"},
  };
  for (const Case& c : cases) {
    const auto r = run_command(kXfeat + " match" + c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_NE(r.err.find("xfeat match: error:"), std::string::npos) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << ": the message names " << c.expected << ": "
                                                          << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << ": " << r.out;
  }
}

TEST(MatchCli, UnreadableSecondImageIsNamed) {
  XFEAT_REQUIRE_SHARED(a, "golden/graffiti_1.pgm");
  const std::string missing = make_temp_dir("match_missing") + "/missing.pgm";
  const auto r = run_command(kXfeat + " match" + pair_args(a, missing));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
}  // namespace xfeat
