// cbfnav-qp end to end: the built binary, fed JSON lines, checked line by line.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cbfnav/solvers/qp_solver_registry.h"
#include "qp_json.h"

namespace {

using json = nlohmann::ordered_json;  // keeps the keys in the order written

struct QpRun {
  int exit_code = -1;
  std::vector<json> lines;  // stdout, one parsed JSON value per line
  std::string error;        // stderr
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs cbfnav-qp with `arguments`, `input` on stdin.
QpRun RunQp(const std::string& arguments, const std::string& input) {
  // One set of files per test and process: ctest runs the tests in parallel.
  const std::string stem = ::testing::TempDir() + "/cbfnav_qp_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           std::to_string(getpid());
  const std::string in = stem + "_in.jsonl";
  const std::string out = stem + "_out.jsonl";
  const std::string err = stem + "_err.txt";
  std::ofstream(in) << input;
  const std::string command = std::string("'") + CBFNAV_QP_PATH + "' " + arguments + " < '" + in +
                              "' > '" + out + "' 2> '" + err + "'";
  const int status = std::system(command.c_str());
  QpRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::istringstream lines(ReadFile(out));
  for (std::string line; std::getline(lines, line);) run.lines.push_back(json::parse(line));
  run.error = ReadFile(err);
  for (const std::string& path : {in, out, err}) std::remove(path.c_str());
  return run;
}

// At the VCBF cone's edge: full speed ahead at the box limit and a 0.05 m/s climb
// (known_answers.cc, nominal_outside_box_active).
const char* kActive =
    R"({"u_nom":[1,0,0],"A":[[-1,0,-1]],"b":[-0.05],"lo":[-0.1,-0.1,-0.1],"hi":[0.1,0.1,0.1]})";
// Inactive row: the answer is u_nom itself.
const char* kInactive =
    R"({"id":"second","u_nom":[0.05,-0.02,0.03],"A":[[1,0,0]],"b":[-1],"lo":[-0.1,-0.1,-0.1],"hi":[0.1,0.1,0.1]})";

void ExpectU(const json& line, const std::vector<double>& expected) {
  ASSERT_EQ(line["u"].size(), expected.size()) << line.dump();
  for (size_t j = 0; j < expected.size(); ++j) {
    EXPECT_NEAR(line["u"][j].get<double>(), expected[j], 1e-6) << line.dump();
  }
}

TEST(CbfnavQp, SolvesEachLineWithEveryBackend) {
  for (const std::string& id : cbfnav::solvers::KnownQpSolverIds()) {
    SCOPED_TRACE(id);
    const QpRun run =
        RunQp("--backend " + id, std::string(kActive) + "\n\n  \n" + kInactive + "\n");
    EXPECT_EQ(run.exit_code, 0) << run.error;
    ASSERT_EQ(run.lines.size(), 2U);  // blank lines are skipped
    const json& first = run.lines[0];
    EXPECT_EQ(first["status"], "solved");
    ExpectU(first, {0.1, 0.0, -0.05});
    EXPECT_NEAR(first["objective"].get<double>(), 0.81 + 0.0025, 1e-6);
    EXPECT_EQ(first["message"], "");
    EXPECT_GE(first["iterations"].get<int>(), 0);
    EXPECT_GE(first["solve_time_s"].get<double>(), 0.0);
    EXPECT_FALSE(first.contains("id"));
    EXPECT_EQ(run.lines[1]["id"], "second");
    ExpectU(run.lines[1], {0.05, -0.02, 0.03});
  }
}

TEST(CbfnavQp, WritesTheKeysInTheDocumentedOrder) {
  const QpRun run = RunQp("--backend analytic", std::string(kActive) + "\n");
  ASSERT_EQ(run.lines.size(), 1U);
  std::vector<std::string> keys;
  for (const auto& item : run.lines[0].items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"u", "status", "iterations", "solve_time_s",
                                            "objective", "message"}));
}

TEST(CbfnavQp, MalformedJsonIsReportedAndProcessingContinues) {
  const QpRun run =
      RunQp("--backend analytic", std::string("{\"u_nom\": [1, 0,\n") + kActive + "\n");
  EXPECT_EQ(run.exit_code, 0);
  ASSERT_EQ(run.lines.size(), 2U);
  EXPECT_EQ(run.lines[0]["status"], "invalid_input");
  EXPECT_EQ(run.lines[0]["message"].get<std::string>().rfind("line 1: malformed JSON", 0), 0U)
      << run.lines[0].dump();
  EXPECT_TRUE(run.lines[0]["u"].empty());
  EXPECT_TRUE(run.lines[0]["objective"].is_null());
  EXPECT_EQ(run.lines[1]["status"], "solved");
}

TEST(CbfnavQp, WrongSizesNameTheFieldAndTheLine) {
  const std::string short_lo =
      R"({"u_nom":[1,0,0],"A":[[-1,0,-1]],"b":[-0.05],"lo":[-0.1,-0.1],"hi":[0.1,0.1,0.1]})";
  const std::string ragged =
      R"({"u_nom":[1,0,0],"A":[[-1,0,-1],[1,0]],"b":[0,0],"lo":[-0.1,-0.1,-0.1],"hi":[0.1,0.1,0.1]})";
  const std::string rows_vs_b =
      R"({"u_nom":[1,0,0],"A":[[-1,0,-1]],"b":[0,0],"lo":[-0.1,-0.1,-0.1],"hi":[0.1,0.1,0.1]})";
  const QpRun run = RunQp("--backend nlopt", short_lo + "\n" + ragged + "\n" + rows_vs_b + "\n");
  ASSERT_EQ(run.lines.size(), 3U);
  EXPECT_EQ(run.lines[0]["status"], "invalid_input");
  EXPECT_EQ(run.lines[0]["message"], "line 1: lo has 2 entries, expected 3");
  EXPECT_EQ(run.lines[1]["message"], "line 2: A[1] has 2 entries, A[0] has 3");
  EXPECT_EQ(run.lines[2]["message"], "line 3: A has 1 rows but b has 2 entries");
}

TEST(CbfnavQp, NonFiniteInputIsInvalid) {
  const std::string nan_token =
      R"({"u_nom":[1,NaN,0],"A":[[-1,0,-1]],"b":[-0.05],"lo":[-0.1,-0.1,-0.1],"hi":[0.1,0.1,0.1]})";
  const std::string null_entry =
      R"({"u_nom":[1,0,0],"A":[[-1,null,-1]],"b":[-0.05],"lo":[-0.1,-0.1,-0.1],"hi":[0.1,0.1,0.1]})";
  const QpRun run = RunQp("--backend ipopt", nan_token + "\n" + null_entry + "\n" + kActive + "\n");
  ASSERT_EQ(run.lines.size(), 3U);
  const std::string nan_message = run.lines[0]["message"];
  EXPECT_EQ(run.lines[0]["status"], "invalid_input");
  EXPECT_NE(nan_message.find("line 1: malformed JSON"), std::string::npos) << nan_message;
  EXPECT_NE(nan_message.find("NaN and Infinity are not JSON"), std::string::npos) << nan_message;
  EXPECT_EQ(run.lines[1]["status"], "invalid_input");
  EXPECT_EQ(run.lines[1]["message"].get<std::string>().rfind("line 2: A[0][1] is null", 0), 0U)
      << run.lines[1].dump();
  EXPECT_EQ(run.lines[2]["status"], "solved");
}

TEST(CbfnavQp, MissingAndUnknownKeysAreInvalid) {
  const QpRun run = RunQp("--backend analytic",
                          "{\"u_nom\":[1],\"A\":[],\"b\":[],\"lo\":[0]}\n"
                          "{\"u_nom\":[1],\"A\":[],\"b\":[],\"lo\":[0],\"hi\":[1],\"speed\":2}\n"
                          "[1, 2, 3]\n");
  ASSERT_EQ(run.lines.size(), 3U);
  EXPECT_EQ(run.lines[0]["message"], "line 1: missing key \"hi\"");
  EXPECT_EQ(run.lines[1]["message"].get<std::string>().rfind("line 2: unknown key \"speed\"", 0),
            0U);
  EXPECT_EQ(run.lines[2]["message"].get<std::string>().rfind("line 3: expected an object", 0), 0U);
}

// Inputs found by fuzzing (tests/fuzz/regressions/fuzz_qp_json/): each once ended cbfnav-qp.
TEST(CbfnavQp, HostileLinesAreInvalidAndProcessingContinues) {
  const std::string bad_utf8 = "{\"u_nom\": [\xb7\xb7]}";
  const std::string overflow =
      R"({"u_nom":[1e999],"A":[],"b":[],"lo":[0],"hi":[1]})";
  const QpRun run =
      RunQp("--backend analytic", bad_utf8 + "\n" + overflow + "\n" + kActive + "\n");
  EXPECT_EQ(run.exit_code, 0) << run.error;
  ASSERT_EQ(run.lines.size(), 3U) << run.error;
  const std::string utf8_message = run.lines[0]["message"];
  EXPECT_EQ(utf8_message.rfind("line 1: malformed JSON", 0), 0U) << utf8_message;
  EXPECT_NE(utf8_message.find("<0xB7>"), std::string::npos) << utf8_message;
  const std::string overflow_message = run.lines[1]["message"];
  EXPECT_EQ(overflow_message.rfind("line 2: malformed JSON", 0), 0U) << overflow_message;
  EXPECT_NE(overflow_message.find("number overflow"), std::string::npos) << overflow_message;
  EXPECT_EQ(run.lines[2]["status"], "solved");
}

// A 16,000-entry first row and 16,000 scalar "rows": 2 GB if A were sized before its rows are
// checked. The answer names the first bad row and A stays unallocated.
TEST(CbfnavQp, ALineCannotAskForMoreMemoryThanItHolds) {
  const int n = 16000;
  std::string line = R"({"u_nom":[0],"b":[],"lo":[0],"hi":[0],"A":[[0)";
  for (int j = 1; j < n; ++j) line += ",0";
  line += "]";
  for (int i = 1; i < n; ++i) line += ",0";
  line += "]}";
  cbfnav::solvers::QpProblem problem;
  json id;
  EXPECT_EQ(cbfnav::qp_json::ParseProblemLine(line, &problem, &id),
            "A[1] is number, expected an array of numbers");
  EXPECT_EQ(problem.A.size(), 0);
}

TEST(CbfnavQp, UnknownBackendIsAUsageError) {
  const QpRun run = RunQp("--backend bogus", kActive);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(run.lines.empty());
  EXPECT_NE(run.error.find("unknown QP backend 'bogus'; known: analytic, ipopt, nlopt"),
            std::string::npos)
      << run.error;
}

TEST(CbfnavQp, BadOptionsAreUsageErrors) {
  const QpRun bad_value = RunQp("--backend nlopt --option max_time_s=soon", kActive);
  EXPECT_EQ(bad_value.exit_code, 2);
  EXPECT_NE(bad_value.error.find("max_time_s = 'soon'"), std::string::npos) << bad_value.error;
  const QpRun no_equals = RunQp("--backend nlopt --option max_time_s", kActive);
  EXPECT_EQ(no_equals.exit_code, 2);
  EXPECT_NE(no_equals.error.find("expected key=value"), std::string::npos) << no_equals.error;
  const QpRun missing = RunQp("", kActive);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.error.find("--backend is required"), std::string::npos) << missing.error;
}

TEST(CbfnavQp, OptionsReachTheBackend) {
  const QpRun run = RunQp("--backend nlopt --option algorithm=LD_MMA --option max_iterations=5000",
                          std::string(kActive) + "\n");
  EXPECT_EQ(run.exit_code, 0) << run.error;
  ASSERT_EQ(run.lines.size(), 1U);
  EXPECT_EQ(run.lines[0]["status"], "solved") << run.lines[0].dump();
  EXPECT_NEAR(run.lines[0]["u"][2].get<double>(), -0.05, 1e-4);
}

}  // namespace
