#include "ros_graph.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace rftaxis::ros_test {

namespace {

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("free_port: bind failed");
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

bool port_open(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

// A subscription without Nagle's algorithm: each message as it comes (simulated time runs fast).
template <class M, class F>
ros::Subscriber subscribe_fast(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue, F callback) {
  return nh.subscribe<M>(topic, queue, boost::function<void(const boost::shared_ptr<M const>&)>(callback),
                         ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
}

}  // namespace

Child::Child(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawnp(&pid_, args[0], &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
}

Child::~Child() { stop(5.0); }

bool Child::running() {
  if (reaped_) return false;
  const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) reaped_ = true;
  return !reaped_;
}

int Child::stop(double grace_s) {
  for (const int sig : {SIGINT, SIGTERM, SIGKILL}) {
    if (!running()) break;
    ::kill(-pid_, sig);  // its own process group: the child and what it started
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (running() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!reaped_) return -1;
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : -WTERMSIG(status_);
}

Master::Master(const std::string& work_dir) : dir_(work_dir) {
  std::filesystem::create_directories(dir_ + "/log");
  const int port = free_port();
  uri_ = "http://127.0.0.1:" + std::to_string(port);
  ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::unsetenv("ROS_HOSTNAME");
  ::setenv("ROS_LOG_DIR", (dir_ + "/log").c_str(), 1);
  ::setenv("ROS_HOME", dir_.c_str(), 1);
  ::setenv("ROS_PACKAGE_PATH", RFTAXIS_ROS_DEVEL "/share", 1);
  // The ROS tools are Debian's Python scripts: make sure /usr/bin comes first.
  const char* path = std::getenv("PATH");
  ::setenv("PATH", (std::string("/usr/bin:") + (path ? path : "")).c_str(), 1);
  process_ = std::make_unique<Child>(std::vector<std::string>{RFTAXIS_ROSMASTER, "--core", "-p", std::to_string(port)},
                                     dir_ + "/rosmaster.log");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!port_open(port)) {
    if (std::chrono::steady_clock::now() > until || !process_->running())
      throw std::runtime_error("rosmaster did not come up on port " + std::to_string(port) + " (see " + dir_ +
                               "/rosmaster.log)");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

bool init_test_node(const std::string& name, bool sim_time) {
  if (ros::isInitialized()) return false;
  int argc = 1;
  char arg0[] = "ros_test";
  char* argv[] = {arg0, nullptr};
  ros::init(argc, argv, name, ros::init_options::NoSigintHandler);
  ros::start();  // wall time for the test node: /use_sim_time is not yet set
  ros::param::set("/use_sim_time", sim_time);
  return true;
}

// ---- Watch ----

Watch::Watch(ros::NodeHandle& nh, std::optional<Relay> relay) : nh_(nh), relay_(std::move(relay)) {
  subs_.push_back(
      subscribe_fast<rosgraph_msgs::Clock>(nh_, "/clock", 100, [this](const rosgraph_msgs::Clock::ConstPtr& m) {
        sim_now_ = m->clock.toSec();
        std::lock_guard<std::mutex> lock(mutex_);
        ++counts_.clock;
      }));
  subs_.push_back(subscribe_fast<wifi_sensor::RssiMulti>(
      nh_, "rssi", 1000, [this](const wifi_sensor::RssiMulti::ConstPtr& m) { on_rssi_out(*m); }));
  subs_.push_back(subscribe_fast<nav_msgs::Odometry>(nh_, "odom", 1000, [this](const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.odom;
    odom_recent_.push_back({m->header.stamp.toSec(), Vec2(m->pose.pose.position.x, m->pose.pose.position.y)});
    if (odom_recent_.size() > 400) odom_recent_.pop_front();
  }));
  subs_.push_back(subscribe_fast<nav_msgs::Odometry>(
      nh_, "/rftaxis_fake_robot/ground_truth", 1000, [this](const nav_msgs::Odometry::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counts_.truth;
        const Stamped2 s{m->header.stamp.toSec(), Vec2(m->pose.pose.position.x, m->pose.pose.position.y)};
        truth_recent_.push_back(s);
        if (truth_recent_.size() > 400) truth_recent_.pop_front();
        truth_path_.push_back(s);
      }));
  subs_.push_back(
      subscribe_fast<geometry_msgs::Twist>(nh_, "cmd_vel", 1000, [this](const geometry_msgs::Twist::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counts_.cmd_vel;
        commands_.push_back({sim_now_.load(), m->linear.x, m->linear.y, m->angular.z});
      }));
  subs_.push_back(
      subscribe_fast<std_msgs::String>(nh_, "/rftaxis_ros/status", 100, [this](const std_msgs::String::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counts_.status;
        status_ = m->data;
        statuses_.emplace_back(sim_now_.load(), m->data);
      }));
  subs_.push_back(subscribe_fast<geometry_msgs::PointStamped>(nh_, "/rftaxis_ros/estimate", 10,
                                                              [this](const geometry_msgs::PointStamped::ConstPtr& m) {
                                                                std::lock_guard<std::mutex> lock(mutex_);
                                                                estimate_ = Vec2(m->point.x, m->point.y);
                                                              }));
  subs_.push_back(
      subscribe_fast<std_msgs::Bool>(nh_, "/rftaxis_ros/done", 10, [this](const std_msgs::Bool::ConstPtr& m) {
        if (m->data) done_ = true;
      }));
  subs_.push_back(subscribe_fast<std_msgs::String>(nh_, "/rftaxis_fake_robot/info", 10,
                                                   [this](const std_msgs::String::ConstPtr& m) {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     info_ = m->data;
                                                   }));
  if (relay_) {
    rssi_pub_ = nh_.advertise<wifi_sensor::RssiMulti>("rssi", 1000);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 1000);
    relay_timer_ = nh_.createTimer(ros::Duration(0.02), [this](const ros::TimerEvent&) {
      // rftaxis_ros and this watch listen to the relay: start relaying.
      if (fake_rssi_ || rssi_pub_.getNumSubscribers() < 2 || odom_pub_.getNumSubscribers() < 2) return;
      fake_rssi_ = subscribe_fast<wifi_sensor::RssiMulti>(nh_, "fake/rssi", 1000,
                                                          [this](const wifi_sensor::RssiMulti::ConstPtr& m) {
                                                            wifi_sensor::RssiMulti copy = *m;
                                                            if (relay_->rssi(copy, sim_now_.load(), rssi_pub_))
                                                              rssi_pub_.publish(copy);
                                                          });
      fake_odom_ =
          subscribe_fast<nav_msgs::Odometry>(nh_, "fake/odom", 1000, [this](const nav_msgs::Odometry::ConstPtr& m) {
            nav_msgs::Odometry copy = *m;
            if (relay_->odom(copy, sim_now_.load())) odom_pub_.publish(copy);
          });
    });
  }
}

Watch::~Watch() {
  relay_timer_.stop();
  fake_rssi_.shutdown();
  fake_odom_.shutdown();
  for (auto& s : subs_) s.shutdown();
}

void Watch::on_rssi_out(const wifi_sensor::RssiMulti& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.rssi;
  rssi_.push_back(m);
}

std::string Watch::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::string Watch::status_field(const std::string& key) const {
  const std::string s = " " + status();
  const std::string k = " " + key + "=";
  const auto at = s.find(k);
  if (at == std::string::npos) return "";
  const auto from = at + k.size();
  if (from < s.size() && s[from] == '"') return s.substr(from + 1, s.find('"', from + 1) - from - 1);
  return s.substr(from, s.find(' ', from) - from);
}

double Watch::status_number(const std::string& key) const {
  const std::string v = status_field(key);
  return v.empty() ? -1.0 : std::stod(v);
}

std::vector<std::pair<double, std::string>> Watch::statuses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return statuses_;
}

std::optional<Vec2> Watch::estimate() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return estimate_;
}

std::map<std::string, std::string> Watch::info() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::string> out;
  std::istringstream in(info_);
  std::string item;
  while (in >> item) {
    const auto eq = item.find('=');
    if (eq != std::string::npos) out[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return out;
}

std::optional<std::pair<Vec2, Vec2>> Watch::truth_and_odometry() const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto t = truth_recent_.rbegin(); t != truth_recent_.rend(); ++t)
    for (auto o = odom_recent_.rbegin(); o != odom_recent_.rend(); ++o)
      if (std::abs(o->t - t->t) < 1e-6) return std::make_pair(t->p, o->p);
  return std::nullopt;
}

std::optional<Stamped2> Watch::latest_odometry() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (odom_recent_.empty()) return std::nullopt;
  return odom_recent_.back();
}

std::vector<Stamped2> Watch::truth_path() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return truth_path_;
}

std::vector<Watch::Command> Watch::commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

std::vector<wifi_sensor::RssiMulti> Watch::rssi_messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rssi_;
}

Watch::Counts Watch::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

bool Watch::wait_for(const std::function<bool()>& predicate, double wall_s) const {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_s);
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

std::unique_ptr<Child> launch_fake_robot(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv{RFTAXIS_ROSLAUNCH, RFTAXIS_ROS_DEVEL "/share/rftaxis_ros/launch/fake_robot.launch"};
  argv.insert(argv.end(), args.begin(), args.end());
  return std::make_unique<Child>(argv, log);
}

std::optional<Vec2> estimate_in_world(const Watch& w) {
  const auto estimate = w.estimate();
  const auto pair = w.truth_and_odometry();
  if (!estimate || !pair) return std::nullopt;
  return Vec2(pair->first + (*estimate - pair->second));
}

}  // namespace rftaxis::ros_test
