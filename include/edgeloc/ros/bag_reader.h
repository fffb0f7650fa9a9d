// The one way the offline tools (localize_bag, check_poses, evaluate, eval_perception) read a
// bag. Every error names the file; a file that ends early or has no index says to run
// `rosbag reindex`; an empty bag says so; messages are instantiated only as their recorded
// type (a CompressedImage on an image topic is counted and reported, never dereferenced as
// an Image); when none of the wanted topics is there, the error lists the expected topics and
// types beside the ones the bag has.
#pragma once

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <boost/shared_ptr.hpp>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace edgeloc {

/// A bag that cannot be read (or holds nothing usable). what() names the file.
class BagReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A topic the bag holds: its name, message type and number of messages.
struct BagTopic {
  std::string name, type;
  std::size_t messages = 0;
};

/// A topic a tool wants and the type (ROS data type, "sensor_msgs/Image") it accepts; several
/// entries with the same name accept several types.
struct ExpectedTopic {
  std::string name, type;
};

class BagReader {
 public:
  /// Opens `path` for reading. Throws BagReadError naming the file when it is missing, not a
  /// bag, unindexed or cut short (with the `rosbag reindex` hint), or (unless allow_empty) holds
  /// no message at all.
  explicit BagReader(const std::string& path, bool allow_empty = false);
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::string& path() const { return path_; }
  rosbag::Bag& bag() { return bag_; }
  bool empty() const { return messages_ == 0; }
  std::size_t messages() const { return messages_; }
  /// First and last message time; both ros::Time() for an empty bag.
  ros::Time beginTime() const { return begin_; }
  ros::Time endTime() const { return end_; }
  double duration() const { return empty() ? 0.0 : end_.toSec() - begin_.toSec(); }
  const std::vector<BagTopic>& topics() const { return topics_; }
  /// The topic's entry, or null when the bag does not have it.
  const BagTopic* topic(const std::string& name) const;
  /// Number of messages on `name` with type `type` (0 when absent or of another type).
  std::size_t count(const std::string& name, const std::string& type) const;

  /// "expected: /a (sensor_msgs/Image), ...; <bag> has: /x (sensor_msgs/CompressedImage, 12
  /// messages), ..." (at most 30 of the bag's topics).
  std::string topicReport(const std::vector<ExpectedTopic>& expected) const;
  /// Empty when every expected topic name is in the bag with one of its accepted types;
  /// otherwise one message naming the bag, the missing or mistyped topics and topicReport().
  std::string checkTopics(const std::vector<ExpectedTopic>& expected) const;

  /// Calls f for every message on `topics` in bag time order. rosbag and deserialisation errors
  /// (a chunk cut short, a corrupt message) become BagReadError naming the bag, the topic and
  /// `rosbag reindex`. Exceptions from f pass through unchanged.
  void forEach(const std::vector<std::string>& topics,
               const std::function<void(const rosbag::MessageInstance&)>& f);

  /// The message as M, or null when it was recorded as another type or its bytes do not decode
  /// (each such message is counted for typeProblems()). Errors reading the file throw
  /// BagReadError.
  template <class M>
  boost::shared_ptr<M> as(const rosbag::MessageInstance& m) {
    if (!m.isType<M>()) {
      ++wrong_type_[m.getTopic() + " is " + m.getDataType() + ", expected " +
                    ros::message_traits::DataType<M>::value()];
      return {};
    }
    try {
      return m.instantiate<M>();
    } catch (const rosbag::BagException& e) {  // the file itself: fatal
      throw BagReadError(readError(std::string("message on ") + m.getTopic() + " (" +
                                   m.getDataType() + ") cannot be read: " + e.what()));
    } catch (const std::exception& e) {  // one message's bytes: counted and skipped
      ++wrong_type_[m.getTopic() + " (" + m.getDataType() +
                    ") could not be decoded (corrupt message: " + e.what() + ")"];
      return {};
    }
  }
  /// "N message(s) skipped: /t is X, expected Y" for every topic with messages of a wrong type.
  std::vector<std::string> typeProblems() const;
  std::size_t wrongTypeCount() const;

  /// "<path>: <what> (if the recording was cut short, `rosbag reindex <path>` may recover it)"
  std::string readError(const std::string& what) const;

 private:
  std::string path_;
  rosbag::Bag bag_;
  std::vector<BagTopic> topics_;
  std::size_t messages_ = 0;
  ros::Time begin_, end_;
  std::map<std::string, std::size_t> wrong_type_;
};

/// A string as a JSON string literal (quotes, backslashes and control characters escaped).
/// A tool's --json output and its {"error": ...} on failure are cli::JsonStdout and
/// cli::Parser::error() (include/edgeloc/tools/cli.h).
std::string jsonString(const std::string& s);

/// The package's own directory (for default parameter, calibration and map paths): the
/// ROS_PACKAGE_PATH entry or rospack's answer for "edgeloc", else the directory above the tool's
/// devel or install prefix that holds package.xml; empty when none is found.
std::string packageDir(const char* argv0);

}  // namespace edgeloc
