#include "campaign_workers.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace cbfnav::app {
namespace {

struct Worker {
  pid_t pid = -1;
  int fd = -1;        // the read end of its rows pipe; -1 once it closed
  std::string rows;   // what it wrote
  std::string name;   // "worker k/J"
};

std::runtime_error SystemError(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

// Starts `argv` with its stdout on our stderr and the write end of a new pipe as kWorkerRowsFd.
Worker Spawn(const std::vector<std::string>& argv, std::string name) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw SystemError("pipe");
  // Above kWorkerRowsFd, so that dup2 onto it clears close-on-exec.
  const int write_fd = fcntl(fds[1], F_DUPFD_CLOEXEC, kWorkerRowsFd + 1);
  close(fds[1]);
  if (write_fd < 0) {
    close(fds[0]);
    throw SystemError("fcntl");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, write_fd, kWorkerRowsFd);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  Worker w;
  w.name = std::move(name);
  const int status =
      posix_spawn(&w.pid, "/proc/self/exe", &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(write_fd);
  if (status != 0) {
    close(fds[0]);
    errno = status;
    throw SystemError("cannot start " + w.name);
  }
  w.fd = fds[0];
  return w;
}

// Reads every worker's pipe until all are closed, reporting finished rows.
void Collect(std::vector<Worker>* workers, int total,
             const std::function<void(int, int)>& progress) {
  int done = 0;
  for (;;) {
    std::vector<pollfd> polled;
    std::vector<Worker*> owner;
    for (Worker& w : *workers) {
      if (w.fd >= 0) {
        polled.push_back({w.fd, POLLIN, 0});
        owner.push_back(&w);
      }
    }
    if (polled.empty()) return;
    if (poll(polled.data(), polled.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw SystemError("poll");
    }
    for (std::size_t k = 0; k < polled.size(); ++k) {
      if (polled[k].revents == 0) continue;
      char buffer[1 << 16];
      const ssize_t n = read(polled[k].fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        close(owner[k]->fd);
        owner[k]->fd = -1;
        continue;
      }
      owner[k]->rows.append(buffer, static_cast<std::size_t>(n));
      const int rows = static_cast<int>(std::count(buffer, buffer + n, '\n'));
      if (rows > 0 && progress) {
        done = std::min(total, done + rows);
        progress(done, total);
      }
    }
  }
}

// Empty when the worker exited with 0, else how it ended.
std::string ExitProblem(const Worker& w) {
  int status = 0;
  while (waitpid(w.pid, &status, 0) < 0) {
    if (errno != EINTR) return w.name + ": waitpid failed: " + std::strerror(errno);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFSIGNALED(status)) {
    return w.name + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return w.name + " exited with status " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

std::vector<int> WorkerIndices(const std::vector<int>& indices, int worker, int workers) {
  std::vector<int> mine;
  for (std::size_t k = static_cast<std::size_t>(worker); k < indices.size();
       k += static_cast<std::size_t>(workers)) {
    mine.push_back(indices[k]);
  }
  return mine;
}

std::vector<sim::RunOutcome> FlyInWorkers(const std::vector<std::string>& campaign_args,
                                          const std::vector<int>& indices, int workers,
                                          const std::function<void(int, int)>& progress) {
  std::vector<Worker> started;
  std::string problem;
  for (int k = 0; k < workers && problem.empty(); ++k) {
    std::vector<std::string> argv = {"cbfnav", "montecarlo"};
    argv.insert(argv.end(), campaign_args.begin(), campaign_args.end());
    const std::string part = std::to_string(k) + "/" + std::to_string(workers);
    argv.insert(argv.end(), {"--worker", part});
    try {
      started.push_back(Spawn(argv, "worker " + part));
    } catch (const std::runtime_error& e) {
      problem = e.what();
    }
  }
  Collect(&started, static_cast<int>(indices.size()), progress);
  for (const Worker& w : started) {
    if (std::string why = ExitProblem(w); !why.empty() && problem.empty()) problem = why;
  }
  if (!problem.empty()) throw std::runtime_error(problem);
  std::vector<sim::RunOutcome> runs;
  for (int k = 0; k < workers; ++k) {
    const Worker& w = started[static_cast<std::size_t>(k)];
    std::istringstream rows(w.rows);
    std::vector<sim::RunOutcome> mine;
    try {
      mine = sim::ReadRunsCsv(rows, w.name);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    std::vector<int> got;
    for (const sim::RunOutcome& r : mine) got.push_back(r.index);
    if (got != WorkerIndices(indices, k, workers)) {
      throw std::runtime_error(w.name + " returned " + std::to_string(got.size()) +
                               " runs that are not the ones it was given");
    }
    std::move(mine.begin(), mine.end(), std::back_inserter(runs));
  }
  std::sort(runs.begin(), runs.end(),
            [](const sim::RunOutcome& a, const sim::RunOutcome& b) { return a.index < b.index; });
  return runs;
}

int RunWorker(const sim::CampaignConfig& config, const std::vector<int>& indices) {
  const auto send = [](const std::string& text) {
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n = write(kWorkerRowsFd, text.data() + sent, text.size() - sent);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  };
  std::ostringstream header;
  sim::WriteRunsCsvHeader(header);
  bool ok = send(header.str());
  for (std::size_t k = 0; ok && k < indices.size(); ++k) {
    std::ostringstream row;
    sim::WriteRunsCsvRow(sim::FlyRun(config.base, config.spec, indices[k]), row);
    ok = send(row.str());
  }
  if (!ok) {
    std::cerr << "cbfnav montecarlo worker: cannot write its runs to fd " << kWorkerRowsFd << ": "
              << std::strerror(errno) << "\n";
    return 3;
  }
  return 0;
}

}  // namespace cbfnav::app
