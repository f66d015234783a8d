// `shearjam sweep PLAN.toml [--out DIR] [--jobs K] [--dry-run]`: every state point of a plan as
// an ordinary `shearjam run ... --resume` child process, longest first; locally a pool of K
// workers, under mpirun one worker per rank with rank 0 handing out points dynamically.
#include "sweep_command.hpp"
#include "say.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <optional>
// the C API only: no deprecated MPI C++ bindings
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "shearjam/atomic_file.hpp"
#include "shearjam/dir_lock.hpp"
#include "shearjam/simulation.hpp"
#include "shearjam/sweep_plan.hpp"

namespace fs = std::filesystem;

namespace shearjam_cli {
namespace {

using shearjam::ConfigError;
using shearjam::SweepPlan;

enum class State { New, Interrupted, Done, Running, Failed, Waiting };

const char* state_name(State s) {
  switch (s) {
  case State::New: return "new";
  case State::Interrupted: return "resume";
  case State::Done: return "done";
  case State::Running: return "running";
  case State::Failed: return "failed";
  case State::Waiting: return "waiting";
  }
  return "?";
}

// Finished: summary.json written for the point's full length (as `shearjam run` decides), or
// for a compression, with its jamming block.
bool finished(const fs::path& dir, const shearjam::Config& c, const std::string& command) {
  std::ifstream in(dir / "summary.json");
  if (!in) return false;
  try {
    const auto j = nlohmann::json::parse(in);
    if (command == "jam") return j.contains("jamming");
    return j.at("performance").at("steps").get<long long>() ==
           shearjam::steps_for(c.shear.strain, c.shear.rate, c.integrator.dt);
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

std::string hours(double s) {
  return s < 120 ? fmt::format("{:.0f} s", s) : s < 7200 ? fmt::format("{:.1f} min", s / 60) : fmt::format("{:.1f} h", s / 3600);
}

struct Sweep {
  SweepPlan plan;
  fs::path out;
  std::vector<State> state;
  std::vector<int> order; // points by decreasing cost

  fs::path dir(int i) const { return out / plan.points[i].name; }

  void scan() {
    state.assign(plan.points.size(), State::New);
    for (std::size_t i = 0; i < plan.points.size(); ++i) {
      const fs::path d = dir(static_cast<int>(i));
      if (finished(d, plan.points[i].config, plan.command)) state[i] = State::Done;
      else if (fs::exists(d / "checkpoint.bin") || fs::exists(d / "jam-state.json"))
        state[i] = State::Interrupted;
    }
    order.resize(plan.points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return plan.points[a].cost_seconds > plan.points[b].cost_seconds;
    });
  }

  // The next point ready to run (not done, not running, dependency done), longest first.
  int next() const {
    for (int i : order) {
      const State s = state[i];
      if (s != State::New && s != State::Interrupted) continue;
      const int dep = plan.points[i].depends_on;
      if (dep >= 0 && state[dep] != State::Done) continue;
      return i;
    }
    return -1;
  }

  // Writes the point's resolved config where the child reads it; returns the child's argv.
  std::vector<std::string> command(int i) const {
    const fs::path cfg = out / ".sweep" / fmt::format("point-{}.toml", i);
    shearjam::write_file_atomic(cfg.string(), shearjam::to_toml(plan.points[i].config));
    std::vector<std::string> argv = {"shearjam", plan.command, cfg.string(), "--out", dir(i).string(), "--resume", "--quiet"};
    const int dep = plan.points[i].depends_on;
    if (dep >= 0) {
      argv.push_back("--set");
      argv.push_back("init.from=" + (dir(dep) / "final.gsd").lexically_normal().string());
    }
    return argv;
  }

  void write_state() const {
    nlohmann::json j = {{"points", nlohmann::json::array()}};
    for (std::size_t i = 0; i < plan.points.size(); ++i)
      j["points"].push_back({{"dir", plan.points[i].name}, {"status", state_name(state[i])}});
    shearjam::write_file_atomic((out / "sweep-state.json").string(), j.dump(1) + "\n");
  }

  std::string counts() const {
    int done = 0, running = 0, failed = 0;
    for (auto s : state) done += s == State::Done, running += s == State::Running, failed += s == State::Failed;
    const int left = static_cast<int>(state.size()) - done - running - failed;
    return fmt::format("done {} / running {} / left {}{}", done, running, left,
                       failed ? fmt::format(" / failed {}", failed) : "");
  }
};

bool tty() { return ::isatty(2) != 0; }

// Remaining time from the cost estimates, scaled by how fast the finished ones went.
double eta(const Sweep& sw, double elapsed) {
  double done = 0, left = 0;
  for (std::size_t i = 0; i < sw.state.size(); ++i)
    (sw.state[i] == State::Done ? done : left) += sw.plan.points[i].cost_seconds;
  return done > 0 ? elapsed * left / done : left;
}

volatile std::sig_atomic_t g_sweep_stop = 0;
extern "C" void on_sweep_signal(int) { g_sweep_stop = 1; }

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  fs::create_directories(log.parent_path());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGHUP, SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv("/proc/self/exe", args.data());
    ::_exit(127);
  }
  if (pid < 0) throw std::runtime_error(fmt::format("sweep: fork failed: {}", std::strerror(errno)));
  return pid;
}

// Result of a finished child, as a State (Done, Interrupted or Failed).
State outcome(int status) {
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return State::Done;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 4) return State::Interrupted;
  return State::Failed;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {}", WTERMSIG(status));
  return "stopped";
}

int run_local(Sweep& sw, int jobs, bool quiet) {
  std::map<pid_t, int> running;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0 - std::chrono::hours(1);
  bool stopping = false;
  for (;;) {
    if (g_sweep_stop && !stopping) {
      stopping = true;
      say("\nsweep: stop requested: checkpointing {} running point(s)\n", running.size());
      for (auto& [pid, i] : running) ::kill(pid, SIGTERM);
    }
    while (!stopping && static_cast<int>(running.size()) < jobs) {
      const int i = sw.next();
      if (i < 0) break;
      running[spawn(sw.command(i), sw.dir(i) / "run.log")] = i;
      sw.state[i] = State::Running;
      sw.write_state();
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const int i = running[pid];
      running.erase(pid);
      sw.state[i] = outcome(status);
      if (sw.state[i] == State::Failed)
        say("\nsweep: point {} failed ({}); log: {}\n", sw.plan.points[i].name, describe(status),
                   (sw.dir(i) / "run.log").string());
      sw.write_state();
      continue;
    }
    const auto now = std::chrono::steady_clock::now();
    if (!quiet && now - last_print > std::chrono::seconds(tty() ? 2 : 30)) {
      last_print = now;
      const double el = std::chrono::duration<double>(now - t0).count();
      say("{}sweep: {}  ({:.0f} s, ETA {}){}", tty() ? "\r" : "", sw.counts(), el,
                 hours(eta(sw, el)), tty() ? "\x1b[K" : "\n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  sw.write_state();
  if (!quiet) say("\rsweep: {}\x1b[K\n", sw.counts());
  if (stopping) return 4;
  for (auto s : sw.state)
    if (s != State::Done) return s == State::Failed ? 1 : 4;
  return 0;
}

// MPI: tags for a worker's request (its last point and outcome) and rank 0's answer.
constexpr int kTagRequest = 1, kTagAssign = 2;

int run_mpi(Sweep& sw, bool quiet) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank != 0) { // worker: ask, run, report, until told to stop
    int msg[2] = {-1, 0};
    for (;;) {
      MPI_Send(msg, 2, MPI_INT, 0, kTagRequest, MPI_COMM_WORLD);
      int i = -1;
      MPI_Recv(&i, 1, MPI_INT, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (i < 0) return 0;
      const pid_t pid = spawn(sw.command(i), sw.dir(i) / "run.log");
      int status = 0;
      bool forwarded = false;
      while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (g_sweep_stop && !forwarded) ::kill(pid, SIGTERM), forwarded = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      msg[0] = i;
      msg[1] = static_cast<int>(outcome(status));
      if (outcome(status) == State::Failed)
        say("sweep: rank {}: point {} failed ({}); log: {}\n", rank, sw.plan.points[i].name,
                   describe(status), (sw.dir(i) / "run.log").string());
    }
  }
  // rank 0: schedules (idle workers wait in a queue until a point is ready) and runs points
  // itself between answering requests.
  std::vector<int> idle;
  int workers_left = size - 1;
  pid_t own = -1;
  int own_point = -1;
  bool stopping = false;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0;
  auto any_running = [&] { return std::count(sw.state.begin(), sw.state.end(), State::Running) > 0; };
  for (;;) {
    if (g_sweep_stop && !stopping) {
      stopping = true;
      say("\nsweep: stop requested: every rank checkpoints its point\n");
      if (own > 0) ::kill(own, SIGTERM);
    }
    for (int flag = 1; flag;) { // collect every pending request
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      int msg[2];
      MPI_Recv(msg, 2, MPI_INT, st.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (msg[0] >= 0) sw.state[msg[0]] = static_cast<State>(msg[1]);
      idle.push_back(st.MPI_SOURCE);
      sw.write_state();
    }
    if (own > 0) {
      int status = 0;
      if (::waitpid(own, &status, WNOHANG) == own) {
        sw.state[own_point] = outcome(status);
        if (sw.state[own_point] == State::Failed)
          say("\nsweep: rank 0: point {} failed ({}); log: {}\n", sw.plan.points[own_point].name,
                     describe(status), (sw.dir(own_point) / "run.log").string());
        own = -1;
        sw.write_state();
      }
    }
    while (!stopping && !idle.empty()) { // hand out ready points, longest first
      const int i = sw.next();
      if (i < 0) break;
      sw.state[i] = State::Running;
      MPI_Send(&i, 1, MPI_INT, idle.back(), kTagAssign, MPI_COMM_WORLD);
      idle.pop_back();
      sw.write_state();
    }
    if (!stopping && own < 0) {
      const int i = sw.next();
      if (i >= 0) {
        own = spawn(sw.command(i), sw.dir(i) / "run.log");
        own_point = i;
        sw.state[i] = State::Running;
        sw.write_state();
      }
    }
    // Nothing running and nothing (more) to start: release the idle workers.
    if (!any_running() && own < 0 && (stopping || sw.next() < 0)) {
      for (int r : idle) {
        const int stop = -1;
        MPI_Send(&stop, 1, MPI_INT, r, kTagAssign, MPI_COMM_WORLD);
        --workers_left;
      }
      idle.clear();
      if (workers_left == 0) break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (!quiet && now - last_print > std::chrono::seconds(tty() ? 2 : 30)) {
      last_print = now;
      say("{}sweep ({} ranks): {}{}", tty() ? "\r" : "", size, sw.counts(), tty() ? "\x1b[K" : "\n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  sw.write_state();
  if (!quiet) say("\rsweep ({} ranks): {}\x1b[K\n", size, sw.counts());
  if (stopping) return 4;
  for (auto s : sw.state)
    if (s != State::Done) return s == State::Failed ? 1 : 4;
  return 0;
}

bool under_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

} // namespace

int sweep_command(const SweepArgs& a) {
  std::ifstream in(a.plan);
  if (!in) throw ConfigError(fmt::format("sweep: cannot read {}", a.plan));
  std::stringstream ss;
  ss << in.rdbuf();
  Sweep sw;
  sw.plan = shearjam::parse_sweep_plan(ss.str(), a.plan);
  sw.out = a.out.empty() ? fs::path("sweep") : fs::path(a.out);
  if (a.jobs < 1) throw ConfigError(fmt::format("sweep: --jobs {} (allowed: >= 1)", a.jobs));
  sw.scan();
  if (a.dry_run) {
    double total = 0;
    fmt::print("{:<8} {:>12}  {}\n", "status", "est. cost", "point");
    for (int i : sw.order) {
      const auto& p = sw.plan.points[i];
      if (sw.state[i] != State::Done) total += p.cost_seconds;
      fmt::print("{:<8} {:>12}  {}{}\n", state_name(sw.state[i]), hours(p.cost_seconds), (sw.out / p.name).string(),
                 p.depends_on >= 0 ? fmt::format("  (starts from {})", sw.plan.points[p.depends_on].name) : "");
    }
    fmt::print("{} points, {}; about {} of single-core time left\n", sw.plan.points.size(), sw.counts(), hours(total));
    return 0;
  }
  fs::create_directories(sw.out / ".sweep");
  // One sweep per directory (its points' configs in .sweep/ would collide); under mpirun the
  // lock is rank 0's.
  std::optional<shearjam::DirLock> lock;
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (!rank) rank = std::getenv("PMIX_RANK");
  if (!rank) rank = std::getenv("PMI_RANK");
  if (!rank || std::string(rank) == "0") lock.emplace(sw.out, "sweep");
  struct sigaction sa {};
  sa.sa_handler = on_sweep_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr); // terminal closed: the running points checkpoint
  ::signal(SIGPIPE, SIG_IGN);
  if (under_mpi()) {
    MPI_Init(nullptr, nullptr);
    const int rc = run_mpi(sw, a.quiet);
    MPI_Finalize();
    return rc;
  }
  return run_local(sw, a.jobs, a.quiet);
}

} // namespace shearjam_cli
