// Crash safety of a file memory: a writer process adds chats in transactions and reports each
// one on stdout after its commit returns; this program kills it with SIGKILL at a random moment,
// reopens the file and checks that every reported write is there and SQLite's integrity_check
// says "ok". Repeated ROUNDS times on the same file, each writer continuing where the last died.
//   droidlet_crash_safety [ROUNDS] [SEED]      (the test)
//   droidlet_crash_safety --write DB FIRST     (the writer it starts)
#include <sqlite3.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <thread>

#include "droidlet/memory/sqlite_memory.hpp"

namespace {

int write_forever(const std::string& db, long first) {
  droidlet::memory::SqliteMemory::Config c;
  c.path = db;
  droidlet::memory::SqliteMemory mem(c);
  for (long i = first;; ++i) {
    droidlet::memory::NodeId id = 0;
    mem.transaction([&] {
      id = mem.add_chat("writer", "message " + std::to_string(i), static_cast<double>(i));
      mem.tag(id, "round_marker_" + std::to_string(i % 7));
    });
    std::printf("%ld %lld\n", i, static_cast<long long>(id));  // only after the commit returned
    std::fflush(stdout);
  }
}

std::string integrity(const std::string& db) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) return "cannot open";
  sqlite3_stmt* st = nullptr;
  std::string out = "no answer";
  if (sqlite3_prepare_v2(h, "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--write") return write_forever(argv[2], std::atol(argv[3]));
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 24;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : std::random_device{}();
  std::mt19937 rng(seed);
  const auto dir = std::filesystem::temp_directory_path() / ("droidlet_crash_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "memory.sqlite").string();
  std::map<long, long long> committed;  // message index -> node id
  long next = 0;
  int failures = 0;
  std::printf("crash safety: %d rounds, seed %u\n", rounds, seed);
  for (int round = 0; round < rounds && failures == 0; ++round) {
    int out[2];
    if (::pipe(out) != 0) return 1;
    const pid_t child = ::fork();
    if (child == 0) {
      ::dup2(out[1], 1);
      ::close(out[0]);
      ::close(out[1]);
      ::execl("/proc/self/exe", argv[0], "--write", db.c_str(), std::to_string(next).c_str(), static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    ::close(out[1]);
    // The clock starts at the writer's first reported commit (opening the file may take long on
    // a busy machine); the kill comes 0 ... 300 ms later, mid-transaction most of the time.
    const int ms = std::uniform_int_distribution<int>(0, 300)(rng);
    std::thread killer;
    FILE* in = ::fdopen(out[0], "r");
    long i = 0;
    long long id = 0;
    int seen = 0;
    while (std::fscanf(in, "%ld %lld", &i, &id) == 2) {
      committed[i] = id;
      next = i + 1;
      if (++seen == 1)
        killer = std::thread([child, ms] {
          std::this_thread::sleep_for(std::chrono::milliseconds(ms));
          ::kill(child, SIGKILL);
        });
    }
    std::fclose(in);
    if (killer.joinable()) killer.join();
    if (seen == 0) {
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
      std::printf("round %d: the writer died before its first commit\n", round);
      ++failures;
      break;
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    if (!WIFSIGNALED(status) || WTERMSIG(status) != SIGKILL) {
      std::printf("round %d: the writer ended on its own (status %d)\n", round, status);
      ++failures;
      break;
    }
    const std::string check = integrity(db);
    droidlet::memory::SqliteMemory::Config c;
    c.path = db;
    droidlet::memory::SqliteMemory mem(c);
    std::size_t missing = 0;
    for (const auto& [k, nid] : committed) {
      auto n = mem.get_node(nid);
      if (!n) ++missing;
    }
    std::printf("round %d: killed after %d ms, %d writes reported this round, %zu in all, %zu missing, integrity %s\n",
                round, ms, seen, committed.size(), missing, check.c_str());
    if (missing > 0 || check != "ok") ++failures;
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (committed.empty()) {
    std::printf("FAIL: no write was ever reported\n");
    return 1;
  }
  std::printf(failures == 0 ? "every reported write survived\n" : "FAIL\n");
  return failures == 0 ? 0 : 1;
}
