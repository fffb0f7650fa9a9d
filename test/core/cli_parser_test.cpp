// The tools' one command-line parser (include/edgeloc/tools/cli.h, issue 18).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "edgeloc/tools/cli.h"

using edgeloc::cli::Parser;
using edgeloc::cli::UsageError;

namespace {

// Parses `args` (argv[0] is added) with `p`; returns parse()'s result.
bool run(Parser& p, const std::vector<std::string>& args) {
  std::vector<const char*> argv{"tool"};
  for (const auto& a : args) argv.push_back(a.c_str());
  return p.parse(static_cast<int>(argv.size()), argv.data());
}

// The message of the UsageError parse() throws, or "" when it throws none.
std::string usageError(Parser& p, const std::vector<std::string>& args) {
  try {
    run(p, args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

struct Opts {
  bool json = false, quiet = true;
  std::string bag = "default.bag";
  double gate = 0.1;
  long frames = -1;
  int pairs = 20;
  std::vector<std::string> sites;
};

Parser makeParser(Opts* o) {
  Parser p("tool", "usage: tool --bag FILE [--json]");
  p.flag("--json", &o->json)
      .flag("--verbose", &o->quiet, false)
      .value("--bag", &o->bag)
      .number("--gate", &o->gate)
      .count("--max-frames", &o->frames)
      .count("--pairs", &o->pairs, 1, 1000)
      .list("--site", [o](const std::string& v) { o->sites.push_back(v); });
  return p;
}

}  // namespace

TEST(CliParser, FlagsAndValues) {
  Opts o;
  Parser p = makeParser(&o);
  EXPECT_TRUE(
      run(p, {"--json", "--bag", "a.bag", "--gate", "0.25", "--max-frames", "7", "--verbose"}));
  EXPECT_TRUE(o.json);
  EXPECT_FALSE(o.quiet);
  EXPECT_EQ(o.bag, "a.bag");
  EXPECT_DOUBLE_EQ(o.gate, 0.25);
  EXPECT_EQ(o.frames, 7);
  EXPECT_TRUE(p.given("--json"));
  EXPECT_TRUE(p.given("--bag"));
  EXPECT_FALSE(p.given("--pairs"));
  EXPECT_EQ(p.get("--bag"), "a.bag");
  EXPECT_EQ(p.get("--pairs", "20"), "20");
  EXPECT_EQ(o.pairs, 20);  // defaults stay when an option is not given
}

TEST(CliParser, DefaultsWithoutArguments) {
  Opts o;
  Parser p = makeParser(&o);
  EXPECT_TRUE(run(p, {}));
  EXPECT_FALSE(o.json);
  EXPECT_EQ(o.bag, "default.bag");
  EXPECT_EQ(o.frames, -1);
}

TEST(CliParser, KeyEqualsValue) {
  Opts o;
  Parser p = makeParser(&o);
  EXPECT_TRUE(run(p, {"--bag=b.bag", "--gate=-0.5", "--site=x"}));
  EXPECT_EQ(o.bag, "b.bag");
  EXPECT_DOUBLE_EQ(o.gate, -0.5);
  EXPECT_EQ(o.sites, std::vector<std::string>{"x"});
  // A value that starts with "--" only in the --key=value form.
  EXPECT_TRUE(run(p, {"--bag=--odd"}));
  EXPECT_EQ(o.bag, "--odd");
  // A negative number is a value, not an option.
  EXPECT_TRUE(run(p, {"--gate", "-2"}));
  EXPECT_DOUBLE_EQ(o.gate, -2.0);
}

TEST(CliParser, UnknownOptionThrowsUsageError) {
  Opts o;
  Parser p = makeParser(&o);
  EXPECT_THROW(run(p, {"--no-such-option"}), UsageError);
  EXPECT_EQ(usageError(p, {"--bag", "a.bag", "--fast"}), "unknown option '--fast'");
  EXPECT_EQ(usageError(p, {"--fast=1"}), "unknown option '--fast'");
  EXPECT_EQ(usageError(p, {"stray"}), "unexpected argument 'stray' (options start with --)");
  EXPECT_EQ(usageError(p, {"-x"}), "unexpected argument '-x' (options start with --)");
  // The typed exception is a std::invalid_argument too.
  EXPECT_THROW(run(p, {"--no-such-option"}), std::invalid_argument);
}

TEST(CliParser, MissingValue) {
  Opts o;
  Parser p = makeParser(&o);
  EXPECT_EQ(usageError(p, {"--bag"}), "--bag needs a value");
  // The next option is not taken as the value.
  EXPECT_EQ(usageError(p, {"--bag", "--json"}), "--bag needs a value");
  EXPECT_EQ(usageError(p, {"--json=yes"}), "--json takes no value, got '--json=yes'");
}

TEST(CliParser, MalformedNumbers) {
  Opts o;
  Parser p = makeParser(&o);
  EXPECT_EQ(usageError(p, {"--gate", "nan"}), "--gate expects a finite number, got 'nan'");
  EXPECT_EQ(usageError(p, {"--gate", "0.1x"}), "--gate expects a number, got '0.1x'");
  EXPECT_EQ(usageError(p, {"--max-frames", "-3"}),
            "--max-frames expects a whole number from 0 to 1000000000000, got '-3'");
  EXPECT_EQ(usageError(p, {"--pairs", "0"}),
            "--pairs expects a whole number from 1 to 1000, got '0'");
  EXPECT_EQ(usageError(p, {"--pairs", "1001"}),
            "--pairs expects a whole number from 1 to 1000, got '1001'");
  EXPECT_EQ(usageError(p, {"--pairs", "2.5"}),
            "--pairs expects a whole number from 1 to 1000, got '2.5'");
}

TEST(CliParser, CallbackErrorsBecomeUsageErrors) {
  std::string mode = "a";
  Parser p("tool", "usage: tool");
  p.value("--mode", [&](const std::string& v) {
    if (v != "a" && v != "b") throw std::invalid_argument("--mode expects a or b, got '" + v + "'");
    mode = v;
  });
  EXPECT_EQ(usageError(p, {"--mode", "c"}), "--mode expects a or b, got 'c'");
  EXPECT_TRUE(run(p, {"--mode", "b"}));
  EXPECT_EQ(mode, "b");
}

TEST(CliParser, RepeatedOption) {
  Opts o;
  Parser p = makeParser(&o);
  // A plain option: the last value wins.
  EXPECT_TRUE(run(p, {"--bag", "a.bag", "--bag", "b.bag", "--json", "--json"}));
  EXPECT_EQ(o.bag, "b.bag");
  EXPECT_EQ(p.get("--bag"), "b.bag");
  EXPECT_TRUE(o.json);
  // A list option sees every value, in order.
  EXPECT_TRUE(run(p, {"--site", "x", "--site", "y", "--site=z"}));
  EXPECT_EQ(o.sites, (std::vector<std::string>{"x", "y", "z"}));
}

TEST(CliParser, Help) {
  for (const std::string h : {"--help", "-h"}) {
    Opts o;
    Parser p = makeParser(&o);
    testing::internal::CaptureStdout();
    const bool go_on = run(p, {"--bag", "a.bag", h, "--no-such-option"});
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_FALSE(go_on) << h;  // the tool exits 0
    EXPECT_EQ(out, "usage: tool --bag FILE [--json]\n") << h;
  }
}

TEST(CliParser, UsageLineAndExitStatus) {
  Parser p("localize_bag", "usage: localize_bag");
  EXPECT_EQ(p.usageLine("unknown option '--fast'"),
            "localize_bag: unknown option '--fast' (see localize_bag --help)");
  testing::internal::CaptureStderr();
  const int rc = p.fail("--bag needs a value");
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "localize_bag: --bag needs a value (see localize_bag --help)\n");
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(edgeloc::cli::kExitUsage, 2);
  EXPECT_EQ(edgeloc::cli::kExitFailed, 1);
  EXPECT_EQ(edgeloc::cli::kExitOk, 0);
}

TEST(CliParser, HasFlag) {
  const char* argv[] = {"tool", "--bag", "a.bag", "--json"};
  EXPECT_TRUE(edgeloc::cli::hasFlag(4, argv, "--json"));
  EXPECT_FALSE(edgeloc::cli::hasFlag(4, argv, "--quiet"));
  EXPECT_FALSE(edgeloc::cli::hasFlag(4, argv, "a"));
}

TEST(CliParser, DeclaringAnOptionTwiceIsAProgrammingError) {
  Parser p("tool", "usage");
  p.flag("--json", [] {});
  EXPECT_THROW(p.flag("--json", [] {}), std::logic_error);
  EXPECT_THROW(p.value("bag", [](const std::string&) {}), std::logic_error);
}

// Issue 13: a tool with --json prints exactly one {"error": "<tool>: <message>"} on stdout when
// it fails, bad arguments included, beside the one stderr line; the exit status is kept.
TEST(CliParser, JsonErrorObject) {
  EXPECT_EQ(edgeloc::cli::jsonError("tool", "bad \"x\""), "{\"error\": \"tool: bad \\\"x\\\"\"}");
  EXPECT_EQ(edgeloc::cli::jsonError("tool", "a\nb"), "{\"error\": \"tool: a\\nb\"}");
}

namespace {
struct Captured {
  int rc;
  std::string out, err;
};
// Parses `args` with a parser that declares --json with json(), then fails with `code`.
Captured failWith(const std::vector<std::string>& args, int code, const std::string& message) {
  bool json = false;
  Parser p("bench", "usage: bench [--json]");
  p.json(&json).flag("--quiet", [] {});
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  Captured c;
  try {
    run(p, args);
    c.rc = p.error(code, message);
  } catch (const UsageError& e) {
    c.rc = p.fail(e.what());
  }
  c.out = testing::internal::GetCapturedStdout();
  c.err = testing::internal::GetCapturedStderr();
  return c;
}
}  // namespace

TEST(CliParser, JsonErrorOnFailure) {
  // A failed run: the stderr line and the same message as JSON on stdout, exit 1.
  Captured c = failWith({"--json"}, edgeloc::cli::kExitFailed, "x.bag: no such file");
  EXPECT_EQ(c.rc, 1);
  EXPECT_EQ(c.err, "bench: x.bag: no such file\n");
  EXPECT_EQ(c.out, "{\"error\": \"bench: x.bag: no such file\"}\n");
  // A bad command line before --json (parsing stops there): still the JSON, exit 2.
  c = failWith({"--no-such-option", "--json"}, 0, "");
  EXPECT_EQ(c.rc, 2);
  EXPECT_EQ(c.err, "bench: unknown option '--no-such-option' (see bench --help)\n");
  EXPECT_EQ(c.out, "{\"error\": \"bench: unknown option '--no-such-option'\"}\n");
  // Exit 2 found after parsing gets the usage hint on stderr too.
  c = failWith({"--json"}, edgeloc::cli::kExitUsage, "--initial is outside the map");
  EXPECT_EQ(c.rc, 2);
  EXPECT_EQ(c.err, "bench: --initial is outside the map (see bench --help)\n");
  EXPECT_EQ(c.out, "{\"error\": \"bench: --initial is outside the map\"}\n");
  // Without --json: nothing on stdout.
  c = failWith({"--quiet"}, edgeloc::cli::kExitFailed, "x.bag: no such file");
  EXPECT_EQ(c.rc, 1);
  EXPECT_EQ(c.out, "");
  EXPECT_EQ(c.err, "bench: x.bag: no such file\n");
}

TEST(CliParser, JsonErrorOnlyOnceAndOnlyWithJsonDeclared) {
  bool json = false;
  Parser p("bench", "usage");
  p.json(&json);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  run(p, {"--json"});
  EXPECT_TRUE(json);
  EXPECT_TRUE(p.jsonRequested());
  p.error(1, "first");
  p.error(1, "second");  // stderr has both; stdout keeps exactly one object
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "{\"error\": \"bench: first\"}\n");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "bench: first\nbench: second\n");
  // --json declared with flag() (a tool whose --json means something else): no JSON errors.
  Opts o;
  Parser q = makeParser(&o);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  run(q, {"--json"});
  EXPECT_FALSE(q.jsonRequested());
  q.error(1, "failed");
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  testing::internal::GetCapturedStderr();
}

// While a JsonStdout lives, stdout (fd 1) goes to stderr and the one object to the real stdout;
// error() writes its object through it and not a second time after the tool's own.
TEST(CliParser, JsonErrorThroughJsonStdout) {
  bool json = false;
  Parser p("bench", "usage");
  p.json(&json);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  run(p, {"--json"});
  {
    edgeloc::cli::JsonStdout jout(p.jsonRequested());
    p.setJsonStdout(&jout);
    EXPECT_TRUE(jout.enabled());
    std::printf("a library's progress line\n");
    p.error(1, "failed");
    jout.print("{\"late\": 1}");  // ignored: one object per run
  }
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "{\"error\": \"bench: failed\"}\n");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("a library's progress line\n"), std::string::npos) << err;
  EXPECT_NE(err.find("bench: failed\n"), std::string::npos) << err;
}
