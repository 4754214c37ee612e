// `cbfnav sitl` and `cbfnav offboard` as two processes on loopback, started here: the setting-1
// flight over MAVLink and an RTP H.264 camera stream, the vehicle's failsafe when the companion
// dies, the companion's exit when the vehicle dies, and a dry run that commands nothing.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A UDP port nobody uses now (bound and released).
int FreeUdpPort() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t size = sizeof(a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size);
  close(fd);
  return ntohs(a.sin_port);
}

// One child process of the test, its output in files; killed if still running at the end.
class Process {
 public:
  Process(const std::vector<std::string>& args, const std::string& log_stem) : log_(log_stem) {
    pid_ = fork();
    if (pid_ == 0) {
      const int out = open((log_stem + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open((log_stem + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, 1);
      dup2(err, 2);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Process() {
    if (running()) {
      kill(pid_, SIGKILL);
      Wait(5.0);
    }
  }
  bool running() {
    if (exit_code_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return false;
    }
    return true;
  }
  /// The exit code, or nullopt if it is still running after timeout_s.
  std::optional<int> Wait(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (running() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return exit_code_;
  }
  void Signal(int signal) { kill(pid_, signal); }
  std::string out() const { return ReadFile(log_ + ".out"); }
  std::string err() const { return ReadFile(log_ + ".err"); }

 private:
  pid_t pid_ = -1;
  std::string log_;
  std::optional<int> exit_code_;
};

struct Ports {
  int mavlink = FreeUdpPort();
  int video = FreeUdpPort();
};

class OffboardSitl : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/offboard_sitl_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
           std::to_string(getpid());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }

  std::unique_ptr<Process> StartSitl(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {CBFNAV_PATH, "sitl", "--config", "configs/setting1.yaml",
                                     "--mavlink", "udpout://127.0.0.1:" + std::to_string(ports_.mavlink),
                                     "--video", "udp://127.0.0.1:" + std::to_string(ports_.video),
                                     "--out", dir_ + "/sitl", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(args, dir_ + "/sitl");
  }

  std::unique_ptr<Process> StartOffboard(const std::vector<std::string>& extra) {
    std::vector<std::string> args = {CBFNAV_PATH, "offboard", "--config", "configs/setting1.yaml",
                                     "--mavlink", "udp://127.0.0.1:" + std::to_string(ports_.mavlink),
                                     "--video", "udp:" + std::to_string(ports_.video),
                                     "--out", dir_ + "/offboard", "--no-plots", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(args, dir_ + "/offboard");
  }

  // Waits until the vehicle is armed and its body origin at least `height_m` above the base's
  // top (at rest it is 0.2 m above it), from truth.csv.
  bool WaitAirborne(double height_m, double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < deadline) {
      std::istringstream lines(ReadFile(dir_ + "/sitl/truth.csv"));
      std::string line, last;
      while (std::getline(lines, line)) if (!line.empty()) last = line;
      std::vector<std::string> cells;
      std::stringstream split(last);
      for (std::string cell; std::getline(split, cell, ',');) cells.push_back(cell);
      if (cells.size() == 23 && cells[2] == "1" && std::stod(cells[5]) < -height_m) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  json Json(const std::string& path) {
    const std::string text = ReadFile(path);
    EXPECT_FALSE(text.empty()) << path << " missing";
    return text.empty() ? json::object() : json::parse(text);
  }

  std::string dir_;
  Ports ports_;
};

TEST_F(OffboardSitl, BothProcessesFlySettingOneAndLandOnTheTarget) {
  auto sitl = StartSitl();
  auto offboard = StartOffboard({"--arm", "--truth", dir_ + "/sitl/truth.csv"});
  const std::optional<int> offboard_exit = offboard->Wait(150.0);
  const std::optional<int> sitl_exit = sitl->Wait(10.0);
  ASSERT_TRUE(offboard_exit.has_value()) << "the offboard app hung";
  ASSERT_TRUE(sitl_exit.has_value()) << "the vehicle hung";
  EXPECT_EQ(*offboard_exit, 0) << offboard->err();
  EXPECT_EQ(*sitl_exit, 0) << sitl->err();
  const json truth = Json(dir_ + "/sitl/truth.json");
  const json summary = Json(dir_ + "/offboard/summary.json");
  ASSERT_TRUE(truth.contains("outcome"));
  EXPECT_EQ(truth["outcome"], "landed_on_target");
  ASSERT_TRUE(truth["landing_error_m"].is_number()) << truth.dump(1);
  EXPECT_LT(truth["landing_error_m"].get<double>(), 0.02);
  EXPECT_EQ(truth["touchdown"]["surface"], "target_platform");
  EXPECT_EQ(summary["outcome"], "landed");
  EXPECT_EQ(truth["setpoints"]["invalid"], 0);
  EXPECT_EQ(truth["decoder"]["crc_errors"], 0);
  const json& off = summary["offboard"];
  EXPECT_EQ(off["state"], "done");
  // PX4 drops out of OFFBOARD below 2 Hz: the setpoints never paused that long.
  EXPECT_LT(truth["setpoints"]["interval_max_s"].get<double>(), 0.5);
  EXPECT_GT(off["frames_with_exposure_time"].get<int>(), 500);
  // The vehicle's barometer reached the navigator: zeroed on the field's 488 m (its 0.1 m noise
  // over 25 readings: 0.02 m), then every 50 Hz reading fused (a few in a hundred may be lost
  // to the 100 Hz HIGHRES_IMU's timing)
  ASSERT_TRUE(off["barometer"]["boot_altitude_m"].is_number()) << off.dump(1);
  EXPECT_NEAR(off["barometer"]["boot_altitude_m"].get<double>(), 488.0, 0.1);
  EXPECT_GT(off["barometer"]["readings_fused"].get<double>(),
            0.9 * 50.0 * summary["mission_time_s"].get<double>());
  std::printf("landing error %.4f m (vehicle truth), %.4f m (offboard, merged truth)\n",
              truth["landing_error_m"].get<double>(), summary["landing_error_m"].get<double>());
  const json& latency = off["latency_exposure_to_command_s"];
  std::printf("latency exposure->command: median %.1f ms, p99 %.1f ms, max %.1f ms (%d frames)\n",
              1e3 * latency["median_s"].get<double>(), 1e3 * latency["p99_s"].get<double>(),
              1e3 * latency["max_s"].get<double>(), latency["count"].get<int>());
  std::printf("setpoint interval at the vehicle: median %.2f ms, p99 %.2f ms, max %.2f ms, "
              "std %.2f ms (%d received)\n",
              1e3 * truth["setpoints"]["interval_median_s"].get<double>(),
              1e3 * truth["setpoints"]["interval_p99_s"].get<double>(),
              1e3 * truth["setpoints"]["interval_max_s"].get<double>(),
              1e3 * truth["setpoints"]["jitter_std_s"].get<double>(),
              truth["setpoints"]["received"].get<int>());
  std::printf("frames received %.1f Hz (%d received, %d rendered, %d dropped by the renderer)\n",
              off["frame_rate_hz"].get<double>(), off["frames_received"].get<int>(),
              truth["camera"]["frames_written"].get<int>(), truth["camera"]["frames_dropped"].get<int>());
}

TEST_F(OffboardSitl, KillingTheOffboardAppMidFlightEngagesTheVehiclesFailsafe) {
  auto sitl = StartSitl();
  auto offboard = StartOffboard({"--arm"});
  ASSERT_TRUE(WaitAirborne(0.6, 60.0)) << offboard->err() << sitl->err();
  offboard->Signal(SIGKILL);
  const auto killed = Clock::now();
  ASSERT_TRUE(offboard->Wait(5.0).has_value());
  // The vehicle holds, lands, disarms and exits (COM_OF_LOSS_T 1 s, hold 2 s, land 0.5 m/s).
  const std::optional<int> sitl_exit = sitl->Wait(40.0);
  ASSERT_TRUE(sitl_exit.has_value()) << "the vehicle did not land by itself";
  EXPECT_EQ(*sitl_exit, 0) << sitl->err();
  const json truth = Json(dir_ + "/sitl/truth.json");
  std::optional<double> hold_s, land_s, disarm_s;
  double hold_age_s = 0.0;
  for (const json& e : truth["events"]) {
    const std::string what = e["what"];
    if (what.rfind("failsafe: AUTO.LOITER", 0) == 0 && !hold_s) {
      hold_s = e["t_s"].get<double>();
      hold_age_s = e["setpoint_age_s"].get<double>();
    }
    if (what.rfind("failsafe: AUTO.LAND", 0) == 0) land_s = e["t_s"].get<double>();
    if (what == "disarmed (landed)") disarm_s = e["t_s"].get<double>();
  }
  ASSERT_TRUE(hold_s.has_value()) << truth["events"].dump(1);
  // The failsafe engaged once the last setpoint was older than COM_OF_LOSS_T (1 s), within a
  // plant step of it: not before, and not later.
  EXPECT_GT(hold_age_s, 1.0);
  EXPECT_LT(hold_age_s, 1.0 + 0.005);
  ASSERT_TRUE(land_s.has_value());
  EXPECT_NEAR(*land_s - *hold_s, 2.0, 0.01);
  ASSERT_TRUE(disarm_s.has_value());
  // It landed where it held (the ground, or a robot) and disarmed there, in one piece.
  EXPECT_EQ(truth["outcome"].get<std::string>().rfind("landed_on_", 0), 0u) << truth["outcome"];
  std::printf("failsafe: setpoint age %.3f s at hold (COM_OF_LOSS_T 1 s), land %.2f s later, "
              "disarmed on the ground %.1f s after the hold; %.1f s wall from the kill to exit\n",
              hold_age_s, *land_s - *hold_s, *disarm_s - *hold_s,
              std::chrono::duration<double>(Clock::now() - killed).count());
}

TEST_F(OffboardSitl, KillingTheVehicleEndsTheOffboardAppWithAClearError) {
  auto sitl = StartSitl();
  auto offboard = StartOffboard({"--arm"});
  ASSERT_TRUE(WaitAirborne(0.3, 60.0)) << offboard->err() << sitl->err();
  sitl->Signal(SIGKILL);
  const auto killed = Clock::now();
  // Telemetry timeout 1 s: the app stops sending, writes its outputs and exits well within 5 s.
  const std::optional<int> exit_code = offboard->Wait(5.0);
  const double after_s = std::chrono::duration<double>(Clock::now() - killed).count();
  ASSERT_TRUE(exit_code.has_value()) << "the offboard app hung after the vehicle died";
  EXPECT_EQ(*exit_code, 4);
  EXPECT_NE(offboard->err().find("vehicle link lost: no telemetry for"), std::string::npos)
      << offboard->err();
  EXPECT_NE(offboard->err().find("stopped sending"), std::string::npos);
  EXPECT_LT(after_s, 3.0);
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/offboard/summary.json"));
  std::printf("offboard exit %d, %.2f s after the vehicle was killed\n", *exit_code, after_s);
}

TEST_F(OffboardSitl, ADryRunSendsNothing) {
  auto sitl = StartSitl({"--max-time", "30"});
  auto offboard = StartOffboard({"--dry-run", "--max-time", "4"});
  const std::optional<int> exit_code = offboard->Wait(30.0);
  ASSERT_TRUE(exit_code.has_value());
  EXPECT_EQ(*exit_code, 0) << offboard->err();
  sitl->Signal(SIGTERM);
  ASSERT_TRUE(sitl->Wait(10.0).has_value());
  const json truth = Json(dir_ + "/sitl/truth.json");
  EXPECT_EQ(truth["setpoints"]["received"], 0);
  EXPECT_EQ(truth["commands_received"], 0);
  EXPECT_EQ(truth["decoder"]["frames"], 0);  // not even a heartbeat
  const json summary = Json(dir_ + "/offboard/summary.json");
  EXPECT_EQ(summary["offboard"]["messages_sent"], 0);
  EXPECT_GT(summary["offboard"]["frames_received"].get<int>(), 30);  // it did read the camera
  const std::string log = ReadFile(dir_ + "/offboard/offboard.log");
  EXPECT_NE(log.find("dry run: would send SET_ATTITUDE_TARGET"), std::string::npos) << log;
  EXPECT_NE(log.find("dry run: would send COMMAND_LONG"), std::string::npos) << log;
}

}  // namespace
