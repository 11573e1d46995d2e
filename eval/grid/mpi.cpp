#include "bfar/eval/grid/mpi.hpp"

#include <cstdlib>

#include "bfar/core/error.hpp"

#if BFAR_HAVE_MPI
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bfar/eval/grid/fingerprint.hpp"
#endif

namespace bfar::eval {

bool mpi_compiled() noexcept { return BFAR_HAVE_MPI != 0; }

bool launched_by_mpi() noexcept {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    const char* value = std::getenv(name);
    if (value != nullptr && *value != '\0') return true;
  }
  return false;
}

#if !BFAR_HAVE_MPI

MpiSession::MpiSession() {
  throw Error("bfar was built without MPI: reconfigure with -DBFAR_WITH_MPI=ON "
              "(Debian: apt-get install libopenmpi-dev openmpi-bin)");
}
MpiSession::~MpiSession() = default;

GridOutcome run_grid_mpi(const Grid&, const std::filesystem::path&, const GridRunOptions&,
                         const MpiSession&) {
  throw Error("bfar was built without MPI: reconfigure with -DBFAR_WITH_MPI=ON");
}

#else

namespace {

constexpr int kTagRequest = 1;  // worker -> 0: "" | "R<csv row>" | "E<job>\n<what>"
constexpr int kTagJob = 2;      // 0 -> worker: job index, -1 = stop

// One text for "same jobs, same configuration": every key and fingerprint.
std::string grid_digest(const Grid& grid) {
  std::string text = std::to_string(grid.jobs()) + "\n";
  for (std::size_t j = 0; j < grid.jobs(); ++j) text += format_grid_row(grid.key_row(j)) + "\n";
  return fingerprint_of(text);
}

std::string job_text(const Grid& grid, std::size_t job) {
  const GridRow key = grid.key_row(job);
  return "job " + std::to_string(job) + " (a = " + number_text(key.a) + ", b = " +
         number_text(key.b) + " on " + key.sequence + ")";
}

// The checks every rank makes before any job (see the header): returns
// normally on every rank, or throws on every rank.
void agree(const Grid& grid, const std::exception_ptr& setup_error, int rank) {
  std::string digest = grid_digest(grid);
  std::string root_digest = digest;
  MPI_Bcast(root_digest.data(), static_cast<int>(root_digest.size()), MPI_CHAR, 0,
            MPI_COMM_WORLD);
  int flags[2] = {setup_error ? 0 : 1, digest == root_digest ? 1 : 0};
  int all[2] = {0, 0};
  MPI_Allreduce(flags, all, 2, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (all[0] == 0) {
    if (setup_error) std::rethrow_exception(setup_error);
    throw Error("MPI rank 0 could not prepare the grid (see its error)");
  }
  if (all[1] == 0)
    throw ConfigError("mpi", "rank " + std::to_string(rank),
                      "the ranks do not have the same grid (sequences, frames or configuration "
                      "differ between nodes: every rank must see the same files)");
}

// Rank 0: the store, the coordinator loop and a local worker thread.
class Coordinator {
 public:
  Coordinator(const Grid& grid, GridStore& store, const GridPlan& plan,
              const GridRunOptions& options, int size)
      : grid_(grid), store_(store), options_(options), size_(size), queue_(plan.pending),
        computed_(grid.jobs()) {}

  void run() {
    std::thread local([this] { local_worker(); });
    serve();
    local.join();
    if (error_) std::rethrow_exception(error_);
  }

  std::size_t jobs_run() const { return jobs_run_.load(); }
  std::vector<std::optional<GridRow>>& computed() { return computed_; }

 private:
  void fail(std::exception_ptr e) {
    queue_.stop();
    std::lock_guard lock(mutex_);
    if (!error_) error_ = std::move(e);
  }

  void finish(std::size_t job, GridRow row, bool remote) {
    store_.put(row);
    const std::size_t frames = row.frames;
    computed_[job] = std::move(row);
    jobs_run_.fetch_add(1);
    if (remote && options_.progress) options_.progress(frames);
  }

  void local_worker() noexcept {
    const std::function<void()> on_scan = [this] {
      if (options_.progress) options_.progress(1);
    };
    while (const auto job = queue_.next()) {
      try {
        finish(*job, grid_.run(*job, on_scan), false);
      } catch (...) {
        fail(std::current_exception());
      }
    }
  }

  // A worker's request: its previous job's result or failure, if any.
  void handle(int source, long long assigned, const std::string& message) {
    if (message.empty()) return;  // the first request
    const std::string who = "MPI rank " + std::to_string(source);
    if (assigned < 0) throw Error(who + " sent a result without a job");
    const auto job = static_cast<std::size_t>(assigned);
    if (message[0] == 'E') {
      const std::size_t newline = message.find('\n');
      throw Error(who + ", " + job_text(grid_, job) + ": " +
                  (newline == std::string::npos ? message.substr(1) : message.substr(newline + 1)));
    }
    if (message[0] != 'R') throw Error(who + " sent a malformed message");
    GridRow row = parse_grid_row(std::string_view(message).substr(1), who, 1);
    const GridRow key = grid_.key_row(job);
    if (!row.same_key(key) || row.fingerprint != key.fingerprint)
      throw Error(who + " returned a result that is not " + job_text(grid_, job) +
                  " of this grid");
    row.pfa_ub = key.pfa_ub;
    finish(job, std::move(row), true);
  }

  void serve() {
    std::vector<long long> assigned(static_cast<std::size_t>(size_), -1);
    int active = size_ - 1;
    std::string message;
    while (active > 0) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &status);
      if (flag == 0) {
        // A blocking receive would spin this core; jobs take seconds.
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      message.resize(static_cast<std::size_t>(count));
      const int source = status.MPI_SOURCE;
      MPI_Recv(message.data(), count, MPI_CHAR, source, kTagRequest, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      auto& slot = assigned[static_cast<std::size_t>(source)];
      try {
        handle(source, slot, message);
      } catch (...) {
        fail(std::current_exception());
      }
      long long next = -1;
      if (const auto job = queue_.next()) next = static_cast<long long>(*job);
      MPI_Send(&next, 1, MPI_LONG_LONG, source, kTagJob, MPI_COMM_WORLD);
      slot = next;
      if (next < 0) --active;
    }
  }

  const Grid& grid_;
  GridStore& store_;
  const GridRunOptions& options_;
  int size_;
  GridQueue queue_;
  std::vector<std::optional<GridRow>> computed_;
  std::atomic<std::size_t> jobs_run_{0};
  std::mutex mutex_;
  std::exception_ptr error_;
};

std::size_t work(const Grid& grid) {
  std::string message;
  std::size_t jobs = 0;
  while (true) {
    MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagRequest,
             MPI_COMM_WORLD);
    long long job = -1;
    MPI_Recv(&job, 1, MPI_LONG_LONG, 0, kTagJob, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (job < 0) return jobs;
    try {
      message = "R" + format_grid_row(grid.run(static_cast<std::size_t>(job)));
      ++jobs;
    } catch (const std::exception& e) {
      message = "E" + std::to_string(job) + "\n" + e.what();
    } catch (...) {
      message = "E" + std::to_string(job) + "\nunknown exception";
    }
  }
}

}  // namespace

MpiSession::MpiSession() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized == 0) {
    int provided = MPI_THREAD_SINGLE;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    owns_ = true;
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      throw Error("the MPI library does not support MPI_THREAD_FUNNELED (needed: rank 0 "
                  "runs jobs on a second thread)");
    }
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (owns_) MPI_Finalize();
}

GridOutcome run_grid_mpi(const Grid& grid, const std::filesystem::path& csv,
                         const GridRunOptions& options, const MpiSession& session) {
  const auto start = std::chrono::steady_clock::now();
  const int rank = session.rank();
  std::optional<GridStore> store;
  std::optional<GridPlan> plan;
  std::exception_ptr setup_error;
  if (rank == 0) {
    try {
      store.emplace(csv);
      if (options.restart) store->clear();
      plan = plan_grid(grid, *store);
    } catch (...) {
      setup_error = std::current_exception();
    }
  }
  agree(grid, setup_error, rank);
  if (rank == 0 && options.on_plan) options.on_plan(*plan);

  GridOutcome outcome;
  outcome.jobs_total = grid.jobs();
  if (rank != 0) {
    outcome.root = false;
    outcome.workers = 1;
    outcome.jobs_run = work(grid);
  } else {
    Coordinator coordinator(grid, *store, *plan, options, session.size());
    coordinator.run();
    outcome.jobs_run = coordinator.jobs_run();
    outcome.workers = static_cast<std::size_t>(session.size());
    assemble_rows(grid, *plan, coordinator.computed(), outcome);
  }
  outcome.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

#endif

}  // namespace bfar::eval
