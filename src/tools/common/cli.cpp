#include "edgeloc/tools/cli.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/cli_args.h"

namespace edgeloc {
namespace cli {

std::string jsonError(const std::string& tool, const std::string& message) {
  return "{\"error\": " + calib::Json::quote(tool + ": " + message) + "}";
}

JsonStdout::JsonStdout(bool enabled) {
  if (!enabled) return;
  std::fflush(stdout);
  fd_ = ::dup(STDOUT_FILENO);
  if (fd_ >= 0) ::dup2(STDERR_FILENO, STDOUT_FILENO);
}

JsonStdout::~JsonStdout() {
  if (fd_ < 0) return;
  std::fflush(stdout);
  ::dup2(fd_, STDOUT_FILENO);
  ::close(fd_);
}

void JsonStdout::print(const std::string& json) {
  if (printed_) return;
  printed_ = true;
  const std::string line = json + "\n";
  if (fd_ < 0) {
    std::fwrite(line.data(), 1, line.size(), stdout);
    std::fflush(stdout);
    return;
  }
  std::fflush(stdout);
  std::size_t off = 0;
  while (off < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + off, line.size() - off);
    if (n <= 0) break;
    off += static_cast<std::size_t>(n);
  }
}

bool hasFlag(int argc, const char* const* argv, const std::string& name) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] && name == argv[i]) return true;
  return false;
}

Parser::Parser(std::string tool, std::string usage)
    : tool_(std::move(tool)), usage_(std::move(usage)) {
  if (usage_.empty() || usage_.back() != '\n') usage_ += '\n';
}

Parser& Parser::add(const std::string& name, Option o) {
  if (name.size() < 3 || name.compare(0, 2, "--") != 0 || name == "--help" ||
      name.find('=') != std::string::npos)
    throw std::logic_error("cli::Parser: bad option name '" + name + "'");
  if (!options_.emplace(name, std::move(o)).second)
    throw std::logic_error("cli::Parser: option " + name + " declared twice");
  return *this;
}

Parser& Parser::flag(const std::string& name, std::function<void()> on) {
  Option o;
  o.on = [on](const std::string&) { on(); };
  return add(name, std::move(o));
}

Parser& Parser::flag(const std::string& name, bool* out, bool value) {
  return flag(name, [out, value]() { *out = value; });
}

Parser& Parser::value(const std::string& name, std::function<void(const std::string&)> on) {
  Option o;
  o.takes_value = true;
  o.on = std::move(on);
  return add(name, std::move(o));
}

Parser& Parser::value(const std::string& name, std::string* out) {
  return value(name, [out](const std::string& v) { *out = v; });
}

Parser& Parser::list(const std::string& name, std::function<void(const std::string&)> on) {
  Option o;
  o.takes_value = true;
  o.on = std::move(on);
  return add(name, std::move(o));
}

Parser& Parser::json(bool* out) {
  json_declared_ = true;
  return flag("--json", out);
}

Parser& Parser::number(const std::string& name, double* out) {
  return value(name, [name, out](const std::string& v) { *out = parseNumber(name, v); });
}

long long Parser::readCount(const std::string& name, const std::string& v, double min, double max) {
  // parseCount's message, with the lower bound this option has.
  const double d = parseNumber(name, v);
  if (d < min || d > max || d != std::floor(d))
    throw std::invalid_argument(name + " expects a whole number from " +
                                std::to_string(static_cast<long long>(min)) + " to " +
                                std::to_string(static_cast<long long>(max)) + ", got '" + v + "'");
  return static_cast<long long>(d);
}

bool Parser::parse(int argc, const char* const* argv) {
  last_.clear();
  // Before anything can throw: an unknown option ahead of --json still gets its JSON error.
  json_requested_ = json_declared_ && hasFlag(argc, argv, "--json");
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i] ? argv[i] : "";
    if (arg == "--help" || arg == "-h") {
      std::fputs(usage_.c_str(), stdout);
      std::fflush(stdout);
      return false;
    }
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0)
      throw UsageError("unexpected argument '" + arg + "' (options start with --)");
    const std::size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const auto it = options_.find(name);
    if (it == options_.end()) throw UsageError("unknown option '" + name + "'");
    const Option& o = it->second;
    std::string v;
    if (!o.takes_value) {
      if (eq != std::string::npos) throw UsageError(name + " takes no value, got '" + arg + "'");
    } else if (eq != std::string::npos) {
      v = arg.substr(eq + 1);
    } else {
      // "--pan-tilt --json": the next option is not this one's value.
      if (i + 1 >= argc || std::string(argv[i + 1]).compare(0, 2, "--") == 0)
        throw UsageError(name + " needs a value");
      v = argv[++i];
    }
    try {
      o.on(v);
    } catch (const UsageError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    last_[name] = v;
  }
  return true;
}

std::string Parser::get(const std::string& name, const std::string& def) const {
  const auto it = last_.find(name);
  return it == last_.end() ? def : it->second;
}

std::string Parser::usageLine(const std::string& message) const {
  return tool_ + ": " + message + " (see " + tool_ + " --help)";
}

int Parser::error(int code, const std::string& message) const {
  const std::string line = code == kExitUsage ? usageLine(message) : tool_ + ": " + message;
  std::fflush(stdout);
  std::fprintf(stderr, "%s\n", line.c_str());
  if (json_requested_ && !json_error_printed_ && !(json_stdout_ && json_stdout_->printed())) {
    json_error_printed_ = true;
    const std::string json = jsonError(tool_, message);
    if (json_stdout_) {
      json_stdout_->print(json);
    } else {
      std::fprintf(stdout, "%s\n", json.c_str());
      std::fflush(stdout);
    }
  }
  return code;
}

}  // namespace cli
}  // namespace edgeloc
