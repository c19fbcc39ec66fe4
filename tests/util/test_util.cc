#include "tests/util/test_util.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

namespace bioforage::testing {

std::string SourceDir() { return BIOFORAGE_SOURCE_DIR; }
std::string BinDir() { return BIOFORAGE_BIN_DIR; }

ScratchDir::ScratchDir(const std::string& tag) {
  std::string templ = (std::filesystem::temp_directory_path() / ("bioforage-" + tag + "-XXXXXX"));
  if (mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + templ);
  path_ = templ;
}

ScratchDir::~ScratchDir() {
  if (std::getenv("BIOFORAGE_KEEP_TEST_DIRS") == nullptr) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
}

int UniqueDomain() {
  // Lock files in /tmp make domains unique across the test processes ctest runs in parallel;
  // the lock is held until this process exits.
  std::random_device rd;
  const int start = static_cast<int>(rd() % 80);
  for (int i = 0; i < 80; ++i) {
    const int domain = 150 + (start + i) % 80;
    const std::string path = "/tmp/bioforage-test-domain-" + std::to_string(domain) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: lock held
    close(fd);
  }
  throw std::runtime_error("no free DDS domain in 150..229");
}

int UniqueDomains(int count) {
  std::random_device rd;
  const int span = 80 - count + 1;
  if (count < 1 || span < 1) throw std::runtime_error("bad domain count");
  const int start = static_cast<int>(rd() % static_cast<unsigned>(span));
  for (int i = 0; i < span; ++i) {
    const int first = 150 + (start + i) % span;
    std::vector<int> fds;
    bool all = true;
    for (int d = first; d < first + count && all; ++d) {
      const std::string path = "/tmp/bioforage-test-domain-" + std::to_string(d) + ".lock";
      const int fd = open(path.c_str(), O_CREAT | O_RDWR, 0644);
      if (fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0) {
        fds.push_back(fd);
      } else {
        if (fd >= 0) close(fd);
        all = false;
      }
    }
    if (all) return first;  // the fds stay open: the locks are held
    for (int fd : fds) close(fd);
  }
  throw std::runtime_error("no " + std::to_string(count) + " free DDS domains in 150..229");
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

int RunCommand(const std::string& command, const std::string& log) {
  std::string cmd = command;
  if (!log.empty()) cmd += " > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  if (status == -1) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

Child Start(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed for " + args.at(0));
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return Child(pid);
}

Child::Child(Child&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), ended_(other.ended_), exit_code_(other.exit_code_) {}

Child::~Child() {
  if (pid_ > 0 && !ended_) {
    kill(-pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

bool Child::Wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ended_) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      ended_ = true;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    } else if (r < 0 || std::chrono::steady_clock::now() >= deadline) {
      return false;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return true;
}

void Child::Stop(std::chrono::milliseconds grace) {
  if (ended_) return;
  kill(-pid_, SIGTERM);
  if (!Wait(grace)) {
    kill(-pid_, SIGKILL);
    Wait(std::chrono::milliseconds(5000));
  }
}

}  // namespace bioforage::testing
