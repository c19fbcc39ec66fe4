#include "tests/util/test_util.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/record_io.h"
#include "core/util/clock.h"
#include "process/domain_lock.h"
#include "process/paths.h"

namespace bioforage::testing {
namespace {

constexpr int kFirstTestDomain = 150;
constexpr int kLastTestDomain = 229;

// The domains this test process took, held until it exits.
int KeepDomains(DomainLock lock) {
  static std::mutex mu;
  static std::vector<DomainLock>* held = new std::vector<DomainLock>;  // never destroyed
  const std::lock_guard<std::mutex> guard(mu);
  held->push_back(std::move(lock));
  return held->back().first();
}

DomainLockOptions TestDomains() {
  DomainLockOptions options;
  options.prefix = DomainLock::kTestPrefix;
  return options;
}

}  // namespace

std::string SourceDir() {
  // The build tree's share/bioforage links into the checkout (see the top CMakeLists.txt):
  // default.textproto -> CHECKOUT/configs/default.textproto.
  std::error_code ec;
  const std::filesystem::path config =
      std::filesystem::canonical(DataDir() + "/default.textproto", ec);
  if (ec) throw std::runtime_error("no checkout behind " + DataDir() + ": " + ec.message());
  return config.parent_path().parent_path().string();
}
std::string BinDir() { return BIOFORAGE_BIN_DIR; }
std::string DataDir() { return bioforage::DataDir(); }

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
  return KeepDomains(DomainLock::TakeFree(kFirstTestDomain, kLastTestDomain, TestDomains()));
}

int UniqueDomains(int count) {
  return KeepDomains(
      DomainLock::TakeConsecutive(count, kFirstTestDomain, kLastTestDomain, TestDomains()));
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

std::string RecordFrame(const std::string& payload) {
  std::string frame(kRecordMagic, 4);
  for (uint32_t v :
       {static_cast<uint32_t>(payload.size()), Crc32(payload.data(), payload.size())}) {
    for (int i = 0; i < 4; ++i) frame += static_cast<char>((v >> (8 * i)) & 0xff);
  }
  return frame + payload;
}

std::string ReplaceOnce(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("ReplaceOnce: '" + from + "' not found");
  if (text.find(from, at + 1) != std::string::npos) {
    throw std::runtime_error("ReplaceOnce: '" + from + "' occurs more than once");
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

int RunCommand(const std::string& command, const std::string& log, double timeout_s) {
  ChildOptions options;
  options.log = log;
  options.truncate_log = true;
  options.die_with_parent = true;  // a test killed at its ctest timeout stops what it ran
  Child child = Child::Spawn({"/bin/sh", "-c", command}, options);
  if (!child.Wait(std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)))) {
    child.Signal(SIGKILL);
    child.Wait(std::chrono::milliseconds(-1));
    if (!log.empty()) {
      std::ofstream(log, std::ios::app)
          << "\nRunCommand: killed after " << timeout_s << " s: " << command << "\n";
    }
    return kTimedOut;
  }
  return child.exit_code();
}  // ~Child kills whatever the command left running in its group

Child Start(const std::vector<std::string>& args, const std::string& log) {
  ChildOptions options;
  options.log = log;
  options.truncate_log = true;
  options.die_with_parent = true;
  return Child::Spawn(args, options);
}

bool WaitUntil(const std::function<bool()>& done, double timeout_s, Child* watch) {
  const double deadline = NowSeconds() + timeout_s;
  for (;;) {
    if (done()) return true;
    if (NowSeconds() >= deadline) return false;
    if (watch != nullptr && watch->valid()) {
      // The pause is a wait on the child: a child that ends wakes it at once.
      if (watch->Wait(std::chrono::milliseconds(20))) return done();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
}

bool WaitForText(const std::string& path, const std::string& text, double timeout_s, Child* watch) {
  return WaitUntil([&] { return ReadFile(path).find(text) != std::string::npos; }, timeout_s,
                   watch);
}

nlohmann::json ReadJson(const std::string& path) {
  try {
    return nlohmann::json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

int CountLines(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
  return n;
}

int CountLinesContaining(const std::string& text, const std::string& part) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.find(part) != std::string::npos;
  return n;
}

}  // namespace bioforage::testing
