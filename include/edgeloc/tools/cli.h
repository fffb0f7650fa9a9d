// The one command-line parser of the tools in src/tools (issue 18). ROS-free and free of the
// core's algorithms: the ROS-free tools (edge_stereo_pair) use it as the others do.
//
// The same rules in every tool:
//   --help / -h          the tool's usage on stdout, exit 0 (parse() returns false);
//   --key VALUE          also --key=VALUE; a VALUE that starts with "--" is taken for the next
//                        option (give it as --key=--odd to pass it);
//   --flag               takes no value (--flag=x is refused);
//   an option given twice: the last value wins, except for options declared with list(), whose
//                        callback sees every value in order;
//   anything else        (unknown options, missing values, malformed numbers, stray arguments):
//                        parse() throws UsageError; main() prints
//                        "<tool>: <message> (see <tool> --help)" on stderr and exits 2 (fail());
//   a run that fails     exit 1; success exit 0 (kExitFailed, kExitOk).
//   --json               declared with json(): the tool prints exactly one JSON object on
//                        stdout, on failure too: error() and fail() print
//                        {"error": "<tool>: <message>"} (the message of the stderr line)
//                        whenever --json is on the command line, also when parsing stopped
//                        before it (issue 13). A JsonStdout keeps everything else off stdout.
// Numbers are read with parseNumber / parseCount (include/edgeloc/core/cli_args.h), so their
// messages are the same in every tool ("--gate expects a finite number, got 'nan'").
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace edgeloc {
namespace cli {

constexpr int kExitOk = 0;      ///< success
constexpr int kExitFailed = 1;  ///< the run failed: unreadable input, a failed check
constexpr int kExitUsage = 2;   ///< bad command line

/// A bad command line (exit status 2). Its message names the option and what was expected.
class UsageError : public std::invalid_argument {
 public:
  explicit UsageError(const std::string& message) : std::invalid_argument(message) {}
};

/// True when `argv` holds the flag `name` (e.g. "--json") as a whole argument: for what must be
/// set up before parsing (a --json tool redirects stdout first).
bool hasFlag(int argc, const char* const* argv, const std::string& name);
inline bool hasFlag(int argc, char** argv, const std::string& name) {
  return hasFlag(argc, const_cast<const char* const*>(argv), name);
}

/// `{"error": "<tool>: <message>"}`, one line: what a --json tool prints on stdout on failure.
std::string jsonError(const std::string& tool, const std::string& message);

/// For a tool's --json: while it lives, file descriptor 1 points at stderr (so ROS, library and
/// progress output cannot reach stdout), and print() writes the one JSON object to the real
/// stdout. Disabled (enabled = false): print() writes to stdout as usual.
class JsonStdout {
 public:
  explicit JsonStdout(bool enabled);
  ~JsonStdout();
  JsonStdout(const JsonStdout&) = delete;
  JsonStdout& operator=(const JsonStdout&) = delete;
  bool enabled() const { return fd_ >= 0; }
  /// Writes `json` and a newline to the real stdout (once; later calls are ignored).
  void print(const std::string& json);
  /// Whether print() has written its object.
  bool printed() const { return printed_; }

 private:
  int fd_ = -1;
  bool printed_ = false;
};

class Parser {
 public:
  /// `tool`: the program's name in messages; `usage`: the text --help prints (a newline is
  /// added when it lacks one).
  Parser(std::string tool, std::string usage);

  /// --name without a value: `on` is called each time it is given.
  Parser& flag(const std::string& name, std::function<void()> on);
  /// --name without a value: sets *out to `value`.
  Parser& flag(const std::string& name, bool* out, bool value = true);
  /// --name VALUE: `on` is called with the value (the last call wins for a target it sets). A
  /// std::invalid_argument thrown by `on` becomes a UsageError with the same message.
  Parser& value(const std::string& name, std::function<void(const std::string&)> on);
  /// --name VALUE into *out.
  Parser& value(const std::string& name, std::string* out);
  /// --name VALUE, repeatable: `on` sees every value in order (e.g. --site a --site b).
  Parser& list(const std::string& name, std::function<void(const std::string&)> on);
  /// --json into *out: the tool prints one JSON object on stdout. With it, error() and fail()
  /// print jsonError() on stdout when --json is on the command line.
  Parser& json(bool* out);
  /// --name NUMBER: a finite number (parseNumber).
  Parser& number(const std::string& name, double* out);
  /// --name N: a whole number in [min, max] ("--name expects a whole number from MIN to MAX, got
  /// 'V'", parseCount's message; malformed numbers get parseNumber's).
  template <typename T>
  Parser& count(const std::string& name, T* out, double min = 0, double max = 1e12) {
    return value(name, [this, name, out, min, max](const std::string& v) {
      *out = static_cast<T>(readCount(name, v, min, max));
    });
  }

  /// Parses argv[1..]. Returns false after printing the usage on stdout when --help or -h is
  /// given (the tool then exits 0); throws UsageError for anything it cannot take.
  bool parse(int argc, const char* const* argv);
  bool parse(int argc, char** argv) { return parse(argc, const_cast<const char* const*>(argv)); }

  /// Whether --name was given (after parse()).
  bool given(const std::string& name) const { return last_.count(name) > 0; }
  /// The last value given for --name, or `def` (after parse()).
  std::string get(const std::string& name, const std::string& def = "") const;

  const std::string& tool() const { return tool_; }
  const std::string& usage() const { return usage_; }
  /// "<tool>: <message> (see <tool> --help)", the one stderr line of a bad command line.
  std::string usageLine(const std::string& message) const;
  /// Whether the tool declared json() and --json is on the command line (known once parse()
  /// has been called, also when it threw).
  bool jsonRequested() const { return json_requested_; }
  /// Where error() writes its JSON object while `out` redirects stdout (nullptr: stdout).
  void setJsonStdout(JsonStdout* out) { json_stdout_ = out; }

  /// The one failure path of the tools: prints "<tool>: <message>" on stderr (usageLine(message)
  /// when `code` is kExitUsage) and, when jsonRequested(), jsonError(tool, message) on stdout
  /// (through the JsonStdout given to setJsonStdout(), if any; at most one object per run);
  /// returns `code`: `return p.error(cli::kExitFailed, e.what());`.
  int error(int code, const std::string& message) const;
  /// error(kExitUsage, message): `return p.fail(e.what());` after parse() threw.
  int fail(const std::string& message) const { return error(kExitUsage, message); }

 private:
  struct Option {
    bool takes_value = false;
    std::function<void(const std::string&)> on;
  };
  Parser& add(const std::string& name, Option o);
  static long long readCount(const std::string& name, const std::string& v, double min, double max);

  std::string tool_, usage_;
  std::map<std::string, Option> options_;
  std::map<std::string, std::string> last_;
  bool json_declared_ = false, json_requested_ = false;
  JsonStdout* json_stdout_ = nullptr;
  mutable bool json_error_printed_ = false;
};

}  // namespace cli
}  // namespace edgeloc
