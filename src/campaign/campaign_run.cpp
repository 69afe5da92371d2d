#include "cdpr/campaign/campaign_run.hpp"

#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "cdpr/campaign/mpi_driver.hpp"
#include "cdpr/campaign/results_store.hpp"
#include "cdpr/campaign/run_queue.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"

namespace cdpr::campaign {
namespace fs = std::filesystem;

bool under_mpi() { return mpi::mpi_available() && mpi::launched(); }

namespace {

// Counts and reports progress; the store itself is thread-safe.
class Recorder {
 public:
  Recorder(ResultsStore& store, const CampaignOptions& options, std::size_t total)
      : store_(store), options_(options), total_(total), start_(std::chrono::steady_clock::now()) {
    progress_.total = total;
    progress_.done = already_;
  }
  void set_already(std::size_t n) { already_ = progress_.done = n; }
  void accept(const RunResult& r, const std::string& worker) {
    store_.append(r, worker);
    const std::lock_guard lock(mutex_);
    ++session_;
    if (r.failed) ++progress_.failed;
    progress_.done = already_ + session_;
    progress_.elapsed_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = static_cast<double>(session_) / progress_.elapsed_seconds;
    progress_.eta_seconds = static_cast<double>(total_ - progress_.done) / rate;
    if (options_.on_progress) options_.on_progress(progress_);
  }
  std::size_t session() const { return session_; }
  std::size_t failed() const { return progress_.failed; }

 private:
  ResultsStore& store_;
  const CampaignOptions& options_;
  std::size_t total_, already_ = 0, session_ = 0;
  std::chrono::steady_clock::time_point start_;
  CampaignProgress progress_;
  std::mutex mutex_;
};

std::vector<std::size_t> part_of(const io::Campaign& campaign, const CampaignOptions& options) {
  std::vector<std::size_t> part;
  for (std::size_t r = options.shard_index - 1; r < campaign.run_count(); r += options.shard_count)
    part.push_back(r);
  return part;
}

void check_options(const CampaignOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count)
    throw InputError(
        "--shard", std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count),
        "I/K with 1 <= I <= K");
  if (options.jobs < 0) throw InputError("--jobs", std::to_string(options.jobs), "N >= 1");
}

}  // namespace

CampaignOutcome run_campaign(const io::Campaign& campaign, const CampaignOptions& options) {
  check_options(options);
  const std::vector<std::size_t> part = part_of(campaign, options);
  CampaignOutcome outcome;
  std::unique_ptr<ResultsStore> store;
  std::unique_ptr<Recorder> recorder;
  // Opens DIR (rank 0 / the only process) and lists what this session must run.
  auto open_store = [&] {
    store = std::make_unique<ResultsStore>(options.out_dir, campaign, options.resume,
                                           options.on_warning);
    // An earlier session's summary must not pass for this one's if the figures fail this time.
    std::error_code ignored;
    for (const char* stale : {"summary.md", "campaign_distributions.png", "campaign_versus.png"})
      fs::remove(fs::path(options.out_dir) / stale, ignored);
    recorder = std::make_unique<Recorder>(*store, options, part.size());
    std::vector<std::size_t> pending;
    std::size_t already = 0;
    for (const std::size_t r : part) (store->done()[r] ? ++already : (pending.push_back(r), 0));
    recorder->set_already(already);
    outcome.skipped = already;
    return pending;
  };

  if (under_mpi()) {
    mpi::Sinks sinks;
    sinks.pending = open_store;
    sinks.store = [&](const RunResult& r, const std::string& worker) {
      recorder->accept(r, worker);
    };
    const mpi::MpiOutcome m = mpi::run(campaign, sinks);
    outcome.ranks = m.size;
    outcome.writer = m.rank == 0 && m.refusal_exit_code == 0;  // a refused rank 0 wrote nothing
    outcome.worker_exit_code = m.refusal_exit_code;
  } else {
    RunQueue queue(open_store());
    int jobs = options.jobs > 0
                   ? options.jobs
                   : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
    jobs = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs),
                                                  std::max<std::size_t>(1, queue.size())));
    std::vector<std::thread> threads;
    std::mutex error_mutex;
    std::exception_ptr error;
    for (int t = 0; t < jobs; ++t)
      threads.emplace_back([&, t] {
        try {
          const std::string worker = "thread" + std::to_string(t);
          while (const auto run = queue.next())
            recorder->accept(execute_run(campaign, *run), worker);
        } catch (...) {  // an I/O failure of the store: stop this thread, report after the join
          const std::lock_guard lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      });
    for (std::thread& th : threads) th.join();
    if (error) std::rethrow_exception(error);
  }
  if (store) store->finish();
  if (recorder) {
    outcome.runs = recorder->session();
    outcome.failed = recorder->failed();
  }
  return outcome;
}

RunResult run_single(const io::Campaign& campaign, std::size_t run, const std::string& out_dir) {
  if (run >= campaign.run_count())
    throw InputError("--run", std::to_string(run),
                     "a run index below " + std::to_string(campaign.run_count()), campaign.path);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error(out_dir + ": cannot create the output folder (" + ec.message() + ")");
  io::RunOutput output;
  const RunResult result = execute_run(campaign, run, &output);
  const fs::path dir(out_dir);
  io::write_file_atomic((dir / "scenario.yaml").string(),
                        campaign.variant_scenario_yaml(run, true));
  if (!output.controller.empty())  // not for a run that could not even be built
    io::write_run(out_dir, output);
  io::write_file_atomic((dir / "row.csv").string(),
                        runs_csv_header(campaign) + "\n" + result.row + "\n");
  return result;
}

}  // namespace cdpr::campaign
