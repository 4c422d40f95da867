#ifndef PLANTKIT_TESTS_APPS_CHILD_PROCESS_H_
#define PLANTKIT_TESTS_APPS_CHILD_PROCESS_H_

// A plantkit command as a child process for end-to-end tests (acquire and the
// simulator over a real pseudo-terminal): stdin from /dev/null, stdout on a
// pipe read with bounded waits, stderr to a file, SIGKILL on destruction.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace plantkit {
namespace testing_child {

inline double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// A child process with stdin from /dev/null (or, with stdin_terminal, from a
// pseudo-terminal the test types into with Type), stdout on a pipe, stderr to
// a file. Killed (SIGKILL) on destruction if still running.
class Child {
 public:
  Child(const std::vector<std::string>& args,
        const std::string& stderr_path,
        bool stdin_terminal = false) {
    int fds[2];
    if (pipe(fds) != 0) return;
    std::string terminal;
    if (stdin_terminal) {
      keys_ = posix_openpt(O_RDWR | O_NOCTTY);
      if (keys_ < 0 || grantpt(keys_) != 0 || unlockpt(keys_) != 0) return;
      terminal = ptsname(keys_);
    }
    pid_ = fork();
    if (pid_ == 0) {
      const int in = terminal.empty()
                         ? open("/dev/null", O_RDONLY)
                         : open(terminal.c_str(), O_RDWR | O_NOCTTY);
      dup2(in, 0);
      dup2(fds[1], 1);
      const int err =
          open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(err, 2);
      close(fds[0]);
      std::vector<char*> argv;
      for (const std::string& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fds[0];
    fcntl(out_, F_SETFL, O_NONBLOCK);
  }
  ~Child() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      Wait(5.0);
    }
    if (out_ >= 0) close(out_);
    if (keys_ >= 0) close(keys_);
  }
  // Types `text` on the child's terminal (stdin_terminal only).
  bool Type(const std::string& text) {
    return keys_ >= 0 && write(keys_, text.data(), text.size()) ==
                             static_cast<ssize_t>(text.size());
  }
  // Reads stdout until `pred(stdout)` holds or the timeout passes.
  bool ReadUntil(const std::function<bool(const std::string&)>& pred,
                 double timeout_s) {
    const double end = Now() + timeout_s;
    while (true) {
      if (pred(stdout_)) return true;
      if (Now() > end) return false;
      pollfd p{out_, POLLIN, 0};
      poll(&p, 1, 20);
      char buf[4096];
      const ssize_t n = read(out_, buf, sizeof(buf));
      if (n > 0) stdout_.append(buf, static_cast<size_t>(n));
      if (n == 0 && exited_) return pred(stdout_);
      if (n == 0) {
        int status;
        if (waitpid(pid_, &status, WNOHANG) == pid_) {
          exited_ = true;
          exit_code_ =
              WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
      }
    }
  }
  // Waits for exit (draining stdout); -1 on timeout.
  int Wait(double timeout_s) {
    const double end = Now() + timeout_s;
    while (!exited_ && Now() < end) {
      char buf[4096];
      ssize_t n;
      while ((n = read(out_, buf, sizeof(buf))) > 0) stdout_.append(buf, n);
      int status;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        exit_code_ =
            WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        while ((n = read(out_, buf, sizeof(buf))) > 0) stdout_.append(buf, n);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exited_ ? exit_code_ : -1;
  }
  void Signal(int sig) {
    if (pid_ > 0 && !exited_) kill(pid_, sig);
  }
  const std::string& output() const { return stdout_; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  int keys_ = -1;  // master side of the stdin terminal
  bool exited_ = false;
  int exit_code_ = -1;
  std::string stdout_;
};

inline int CountLines(const std::string& text, const std::string& prefix) {
  int n = 0;
  std::istringstream s(text);
  std::string line;
  while (std::getline(s, line)) n += line.rfind(prefix, 0) == 0;
  return n;
}

inline bool WaitForFile(const std::string& path, double timeout_s) {
  const double end = Now() + timeout_s;
  struct stat st;
  while (Now() < end) {
    if (lstat(path.c_str(), &st) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace testing_child
}  // namespace plantkit

#endif  // PLANTKIT_TESTS_APPS_CHILD_PROCESS_H_
