#include "edgeloc/ros/bag_reader.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "edgeloc/core/calibration/cli.h"

namespace edgeloc {

namespace fs = std::filesystem;

namespace {

std::string reindexHint(const std::string& path) {
  return " (if the recording was cut short or its index is missing, `rosbag reindex " + path +
         "` may recover it)";
}

}  // namespace

std::string BagReader::readError(const std::string& what) const {
  return path_ + ": " + what + reindexHint(path_);
}

BagReader::BagReader(const std::string& path, bool allow_empty) : path_(path) {
  std::error_code ec;
  if (path.empty()) throw BagReadError("no bag given");
  if (!fs::exists(path, ec)) throw BagReadError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw BagReadError(path + ": is a directory, not a bag");
  const auto size = fs::file_size(path, ec);
  if (!ec && size == 0) throw BagReadError(path + ": empty file (0 bytes), not a bag");
  {
    std::ifstream f(path, std::ios::binary);
    char magic[13] = {0};
    f.read(magic, 13);
    if (!f || std::string(magic, 13) != "#ROSBAG V2.0\n")
      throw BagReadError(
          path + ": not a ROS bag (version 2.0 header missing)" +
          (std::string(magic, 8) == "#ROSBAG " ? " or an unsupported bag version" : std::string()));
  }
  try {
    bag_.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException& e) {
    throw BagReadError(readError(std::string("the bag has no index: ") + e.what()));
  } catch (const std::exception& e) {
    throw BagReadError(readError(std::string("cannot open the bag: ") + e.what()));
  }
  try {
    rosbag::View all(bag_);
    std::map<std::pair<std::string, std::string>, std::size_t> per;
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      per.emplace(std::make_pair(c->topic, c->datatype), 0);
    // Counts per topic and type from the index (no message is read).
    for (const auto& [key, n] : per) {
      (void)n;
      rosbag::View v(bag_, [&key](const rosbag::ConnectionInfo* c) {
        return c->topic == key.first && c->datatype == key.second;
      });
      per[key] = v.size();
    }
    for (const auto& [key, n] : per) {
      topics_.push_back({key.first, key.second, n});
      messages_ += n;
    }
    if (messages_ > 0) {
      begin_ = all.getBeginTime();
      end_ = all.getEndTime();
    }
  } catch (const std::exception& e) {
    throw BagReadError(readError(std::string("cannot read the bag's index: ") + e.what()));
  }
  if (messages_ == 0 && !allow_empty)
    throw BagReadError(path + ": the bag holds no messages" +
                       (topics_.empty()
                            ? std::string(" (no topics at all)")
                            : " (" + std::to_string(topics_.size()) + " topics, all empty)") +
                       "; was the recording stopped before anything arrived?");
}

const BagTopic* BagReader::topic(const std::string& name) const {
  for (const auto& t : topics_)
    if (t.name == name) return &t;
  return nullptr;
}

std::size_t BagReader::count(const std::string& name, const std::string& type) const {
  std::size_t n = 0;
  for (const auto& t : topics_)
    if (t.name == name && t.type == type) n += t.messages;
  return n;
}

std::string BagReader::topicReport(const std::vector<ExpectedTopic>& expected) const {
  std::ostringstream os;
  os << "expected:";
  std::map<std::string, std::vector<std::string>> want;
  std::vector<std::string> order;
  for (const auto& e : expected) {
    if (!want.count(e.name)) order.push_back(e.name);
    want[e.name].push_back(e.type);
  }
  for (std::size_t i = 0; i < order.size(); ++i) {
    os << (i ? ", " : " ") << order[i] << " (";
    const auto& types = want[order[i]];
    for (std::size_t k = 0; k < types.size(); ++k) os << (k ? " or " : "") << types[k];
    os << ")";
  }
  os << "; " << path_ << " has:";
  if (topics_.empty()) os << " no topics";
  for (std::size_t i = 0; i < topics_.size() && i < 30; ++i)
    os << (i ? ", " : " ") << topics_[i].name << " (" << topics_[i].type << ", "
       << topics_[i].messages << " messages)";
  if (topics_.size() > 30) os << ", ... (" << topics_.size() - 30 << " more)";
  return os.str();
}

std::string BagReader::checkTopics(const std::vector<ExpectedTopic>& expected) const {
  std::vector<std::string> missing, mistyped;
  std::set<std::string> seen;
  for (const auto& e : expected) {
    if (!seen.insert(e.name).second) continue;
    bool any = false, typed = false;
    for (const auto& t : topics_) {
      if (t.name != e.name) continue;
      any = true;
      for (const auto& e2 : expected)
        if (e2.name == e.name && e2.type == t.type && t.messages > 0) typed = true;
    }
    if (!any)
      missing.push_back(e.name);
    else if (!typed)
      mistyped.push_back(e.name);
  }
  if (missing.empty() && mistyped.empty()) return "";
  std::ostringstream os;
  os << path_ << ":";
  if (!missing.empty()) {
    os << " missing topic" << (missing.size() > 1 ? "s" : "");
    for (std::size_t i = 0; i < missing.size(); ++i) os << (i ? ", " : " ") << missing[i];
  }
  if (!mistyped.empty()) {
    os << (missing.empty() ? "" : ";") << " wrong message type (or no messages) on";
    for (std::size_t i = 0; i < mistyped.size(); ++i) os << (i ? ", " : " ") << mistyped[i];
  }
  os << " (" << topicReport(expected) << ")";
  return os.str();
}

void BagReader::forEach(const std::vector<std::string>& topics,
                        const std::function<void(const rosbag::MessageInstance&)>& f) {
  // Errors of the callback pass through: they are caught and re-thrown outside the rosbag calls.
  struct Passthrough {
    std::exception_ptr e;
  };
  std::string where = "opening the view";
  try {
    rosbag::View view(bag_, rosbag::TopicQuery(topics));
    where = "reading";
    for (auto it = view.begin(); it != view.end(); ++it) {
      const rosbag::MessageInstance& m = *it;
      where = "reading a message on " + m.getTopic();
      try {
        f(m);
      } catch (const BagReadError&) {
        throw;
      } catch (...) {
        throw Passthrough{std::current_exception()};
      }
      where = "reading past a message on " + m.getTopic();
    }
  } catch (const Passthrough& p) {
    std::rethrow_exception(p.e);
  } catch (const BagReadError&) {
    throw;
  } catch (const std::exception& e) {
    throw BagReadError(readError(where + ": " + e.what()));
  }
}

std::vector<std::string> BagReader::typeProblems() const {
  std::vector<std::string> out;
  for (const auto& [what, n] : wrong_type_)
    out.push_back(std::to_string(n) + " message(s) skipped: " + what);
  return out;
}

std::size_t BagReader::wrongTypeCount() const {
  std::size_t n = 0;
  for (const auto& kv : wrong_type_) n += kv.second;
  return n;
}

std::string jsonString(const std::string& s) {
  return calib::Json::quote(s);  // the one JSON string escaper (calibration/cli.h)
}

namespace {

bool isEdgelocPackage(const fs::path& dir) {
  std::ifstream f(dir / "package.xml");
  if (!f) return false;
  const std::string xml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return xml.find("<name>edgeloc</name>") != std::string::npos;
}

}  // namespace

std::string packageDir(const char* argv0) {
  std::error_code ec;
  // 1. ROS_PACKAGE_PATH (set by devel/setup.bash and by roslaunch / rosrun).
  if (const char* rpp = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream ss(rpp);
    std::string entry;
    while (std::getline(ss, entry, ':')) {
      if (entry.empty()) continue;
      for (const fs::path& d : {fs::path(entry), fs::path(entry) / "edgeloc"})
        if (isEdgelocPackage(d)) return fs::canonical(d, ec).string();
    }
  }
  // 2. From the executable: <repo>/build/devel/lib/edgeloc/<tool> or <prefix>/lib/edgeloc/<tool>
  //    (installed: <prefix>/share/edgeloc).
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec && argv0) exe = fs::absolute(argv0, ec);
  for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path()) {
    if (isEdgelocPackage(d)) return d.string();
    if (isEdgelocPackage(d / "share" / "edgeloc")) return (d / "share" / "edgeloc").string();
    // An out-of-tree build directory: its CMakeCache.txt names the source.
    std::ifstream cache(d / "CMakeCache.txt");
    for (std::string line; cache && std::getline(cache, line);) {
      const std::string key = "CMAKE_HOME_DIRECTORY:INTERNAL=";
      if (line.compare(0, key.size(), key) == 0 && isEdgelocPackage(line.substr(key.size())))
        return line.substr(key.size());
    }
  }
  return "";
}

}  // namespace edgeloc
