#include "cdpr/campaign/mpi_driver.hpp"

#include <cstdio>
#include <cstdlib>

#include "cdpr/core/error.hpp"

#ifdef CDPR_HAVE_MPI
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "cdpr/campaign/run_queue.hpp"
#endif

namespace cdpr::campaign::mpi {

bool launched() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(var)) return true;
  return false;
}

#ifndef CDPR_HAVE_MPI

bool mpi_available() { return false; }

MpiOutcome run(const io::Campaign&, const Sinks&) {
  throw Error("cdpr was built without MPI (install libopenmpi-dev and rebuild)");
}

#else

bool mpi_available() { return true; }

namespace {

constexpr int kTagRequest = 1;  // worker → manager: "give me a run" (+ the previous result)
constexpr int kTagWork = 2;     // manager → worker: a run index, or −1: stop
constexpr long long kStop = -1;

// A result travels as text: "run failed wall cpu\nrow".
std::string pack(const RunResult& r) {
  return std::to_string(r.run) + " " + (r.failed ? "1" : "0") + " " +
         std::to_string(r.wall_seconds) + " " + std::to_string(r.cpu_seconds) + "\n" + r.row;
}

RunResult unpack(const std::string& text) {
  RunResult r;
  const std::size_t nl = text.find('\n');
  const std::string head = text.substr(0, nl);
  unsigned long long run = 0;
  int failed = 0;
  std::sscanf(head.c_str(), "%llu %d %lf %lf", &run, &failed, &r.wall_seconds, &r.cpu_seconds);
  r.run = static_cast<std::size_t>(run);
  r.failed = failed != 0;
  r.row = text.substr(nl + 1);
  return r;
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}

// Worker ranks: ask, run, return the result with the next request, until told to stop.
void work(const io::Campaign& campaign, int rank) {
  std::string message;  // empty: the first request
  while (true) {
    check(MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagRequest,
                   MPI_COMM_WORLD),
          "MPI_Send");
    long long run = kStop;
    // Poll instead of blocking: OpenMPI's blocking receive spins a core at 100 %.
    MPI_Request request;
    check(MPI_Irecv(&run, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, &request), "MPI_Irecv");
    for (int flag = 0;;) {
      check(MPI_Test(&request, &flag, MPI_STATUS_IGNORE), "MPI_Test");
      if (flag) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (run == kStop) return;
    message = pack(execute_run(campaign, static_cast<std::size_t>(run)));
    (void)rank;
  }
}

// Rank 0: a thread runs runs from the same queue the remote ranks draw from; the main thread
// answers requests (the only thread calling MPI).
void manage(const io::Campaign& campaign, const Sinks& sinks, int size,
            std::vector<std::size_t> pending) {
  RunQueue queue(std::move(pending));
  std::mutex store_mutex;
  std::exception_ptr local_error;
  std::thread local([&] {
    try {
      while (const auto run = queue.next()) {
        const RunResult r = execute_run(campaign, *run);
        const std::lock_guard lock(store_mutex);
        sinks.store(r, "rank0");
      }
    } catch (...) {
      local_error = std::current_exception();
    }
  });
  int active = size - 1;
  std::string buffer;
  while (active > 0) {
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    buffer.resize(static_cast<std::size_t>(count));
    check(MPI_Recv(buffer.data(), count, MPI_CHAR, status.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (count > 0) {
      const std::lock_guard lock(store_mutex);
      sinks.store(unpack(buffer), "rank" + std::to_string(status.MPI_SOURCE));
    }
    const std::optional<std::size_t> next = queue.next();
    long long run = next ? static_cast<long long>(*next) : kStop;
    if (!next) --active;
    check(MPI_Send(&run, 1, MPI_LONG_LONG, status.MPI_SOURCE, kTagWork, MPI_COMM_WORLD),
          "MPI_Send");
  }
  local.join();
  if (local_error) std::rethrow_exception(local_error);
}

}  // namespace

MpiOutcome run(const io::Campaign& campaign, const Sinks& sinks) {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  MpiOutcome outcome;
  MPI_Comm_rank(MPI_COMM_WORLD, &outcome.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &outcome.size);
  // Rank 0 opens DIR before any run; its refusal reaches every rank, so that all of them (and
  // mpirun) exit with its code instead of an MPI_Abort's 1.
  std::vector<std::size_t> pending;
  std::exception_ptr refusal;
  int code = 0;
  if (outcome.rank == 0) {
    try {
      pending = sinks.pending();
    } catch (const InputError&) {
      code = 2;
      refusal = std::current_exception();
    } catch (...) {
      code = 1;
      refusal = std::current_exception();
    }
  }
  if (refusal) {
    // Said here, before any rank can stop: mpirun may end the job as soon as one rank exits, so
    // a line printed after run() returns (by the CLI) was sometimes lost on a loaded machine.
    try {
      std::rethrow_exception(refusal);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cdpr: %s\n", e.what());
    } catch (...) {
      std::fprintf(stderr, "cdpr: campaign refused (unknown error)\n");
    }
    std::fflush(stderr);
  }
  check(MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (code != 0) {
    MPI_Finalize();
    outcome.refusal_exit_code = code;
    return outcome;
  }
  try {
    if (outcome.rank == 0)
      manage(campaign, sinks, outcome.size, std::move(pending));
    else
      work(campaign, outcome.rank);
  } catch (const std::exception& e) {
    // One rank failing (e.g. the output folder) must not leave the others waiting forever.
    std::fprintf(stderr, "cdpr: rank %d: %s\n", outcome.rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return outcome;
}

#endif

}  // namespace cdpr::campaign::mpi
