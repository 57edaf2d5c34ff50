#include "orchestrator/children.hpp"

#include <algorithm>
#include <chrono>
#include <sched.h>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <linux/close_range.h>
#include <sys/prctl.h>
#include <fstream>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace neuroloco {

Child spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log,
            const std::vector<std::string>& env, int fifo_raise) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The environment is built before the fork (nothing but async-signal-safe calls after it).
  std::vector<std::string> vars = env;
  for (char** e = environ; *e; ++e) {
    const std::string v(*e);
    const std::string key = v.substr(0, v.find('=') + 1);
    bool replaced = false;
    for (const auto& x : env) replaced = replaced || x.rfind(key, 0) == 0;
    if (!replaced) vars.push_back(v);
  }
  std::vector<char*> envp;
  for (auto& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + log + ": " + std::strerror(errno));
  // The child's real-time priority, chosen before the fork.
  sched_param fifo{};
  const bool raise = fifo_raise != 0 && ::sched_getscheduler(0) == SCHED_FIFO && ::sched_getparam(0, &fifo) == 0;
  if (raise) fifo.sched_priority = std::clamp(fifo.sched_priority + fifo_raise, 1, ::sched_get_priority_max(SCHED_FIFO));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error("cannot start " + name + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec (the parent has DDS threads).
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // an orphaned process would join the next run on this domain
    if (::getppid() != parent) ::_exit(126);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close_range(3, ~0U, 0);  // none of the parent's files, sockets or locks
    // Background jobs of non-interactive shells start with SIGINT ignored; children must see it.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    if (raise) (void)::sched_setscheduler(0, SCHED_FIFO, &fifo);  // lowering or raising within the parent's limit
    ::execve(args[0], args.data(), envp.data());
    static const char msg[] = "cannot execute the process\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(fd);
  Child c;
  c.name = name;
  c.pid = pid;
  c.log = log;
  return c;
}

Child* reap(std::vector<Child>& children) {
  Child* first = nullptr;
  for (auto& c : children) {
    if (c.exited) continue;
    int st = 0;
    if (::waitpid(c.pid, &st, WNOHANG) == c.pid) {
      c.exited = true;
      c.status = st;
      if (!first) first = &c;
    }
  }
  return first;
}

void stop_all(std::vector<Child>& children, double grace_s) {
  for (auto& c : children)
    if (!c.exited) ::kill(c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (std::chrono::steady_clock::now() < deadline) {
    reap(children);
    bool all = true;
    for (const auto& c : children) all = all && c.exited;
    if (all) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (auto& c : children)
    if (!c.exited) ::kill(c.pid, SIGKILL);
  for (auto& c : children)
    if (!c.exited) {
      ::waitpid(c.pid, &c.status, 0);
      c.exited = true;
    }
}

void kill_now(Child& c) {
  if (c.exited) return;
  ::kill(c.pid, SIGKILL);
  ::waitpid(c.pid, &c.status, 0);
  c.exited = true;
}

std::string describe_exit(const Child& c) {
  if (!c.exited) return "still running";
  if (WIFEXITED(c.status)) return "exited with status " + std::to_string(WEXITSTATUS(c.status));
  if (WIFSIGNALED(c.status)) return "was killed by signal " + std::to_string(WTERMSIG(c.status));
  return "ended";
}

std::string log_tail(const Child& c, int lines) {
  std::ifstream f(c.log);
  std::vector<std::string> all;
  for (std::string l; std::getline(f, l);) all.push_back(l);
  std::string out;
  for (std::size_t i = all.size() > static_cast<std::size_t>(lines) ? all.size() - static_cast<std::size_t>(lines) : 0;
       i < all.size(); ++i)
    out += "    " + all[i] + "\n";
  return out;
}

}  // namespace neuroloco
