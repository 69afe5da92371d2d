#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>

#include "cdpr/campaign/campaign_run.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/campaign_file.hpp"
#include "commands.hpp"

namespace cdpr::cli {

namespace {

// Digits only: sscanf's %lu would take "-1" as 2^64 - 1 (and " +2" as 2).
std::size_t shard_number(std::string_view digits, const std::string& text) {
  std::size_t n = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (digits.empty() || digits.front() < '0' || digits.front() > '9' || ec != std::errc() ||
      end != digits.data() + digits.size())
    throw InputError("--shard", text, "I/K with 1 <= I <= K (e.g. 2/4)");
  return n;
}

void parse_shard(const std::string& text, campaign::CampaignOptions& options) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError("--shard", text, "I/K with 1 <= I <= K (e.g. 2/4)");
  const std::string_view all(text);
  const std::size_t i = shard_number(all.substr(0, slash), text);
  const std::size_t k = shard_number(all.substr(slash + 1), text);
  if (k < 1 || i < 1 || i > k) throw InputError("--shard", text, "I/K with 1 <= I <= K (e.g. 2/4)");
  options.shard_index = i;
  options.shard_count = k;
}

void print_campaign_progress(const campaign::CampaignProgress& p) {
  std::fprintf(stderr,
               "[cdpr] campaign: %zu/%zu runs done, %zu failed, %.0f s elapsed, ETA %.0f s\n",
               p.done, p.total, p.failed, p.elapsed_seconds, p.eta_seconds);
}

}  // namespace

int run_campaign(const CampaignArgs& args) {
  // Everything is validated here, before any run starts or any file is touched.
  io::Campaign campaign = io::load_campaign(args.campaign);
  campaign.force_preflight = args.force;
  if (args.run >= 0) {
    const campaign::RunResult r =
        campaign::run_single(campaign, static_cast<std::size_t>(args.run), args.out);
    if (!args.quiet) std::fprintf(stderr, "run %lld -> %s/row.csv\n", args.run, args.out.c_str());
    if (r.refused) {  // as `simulate` refuses it: exit 2, the reason on stderr (and in row.csv)
      std::fprintf(stderr,
                   "cdpr: %s: run %lld: refused by the pre-flight check (row.csv says why; "
                   "--force runs it anyway)\n",
                   args.campaign.c_str(), args.run);
      return kExitBadInput;
    }
    return r.failed ? kExitDiverged : kExitOk;
  }
  campaign::CampaignOptions options;
  options.out_dir = args.out;
  options.jobs = args.jobs;
  options.resume = args.resume;
  if (!args.shard.empty()) parse_shard(args.shard, options);
  options.on_warning = [](const std::string& line) {
    std::fprintf(stderr, "cdpr: warning: %s\n", line.c_str());
  };
  if (!args.quiet) {
    // One line a second at most (and the last), so a long campaign does not flood the log.
    options.on_progress = [last = -1.0](const campaign::CampaignProgress& p) mutable {
      if (p.done == p.total || p.elapsed_seconds - last >= 1.0) {
        last = p.elapsed_seconds;
        print_campaign_progress(p);
      }
    };
  }
  const campaign::CampaignOutcome outcome = campaign::run_campaign(campaign, options);
  if (!outcome.writer) return outcome.worker_exit_code;  // rank 0 printed why
  if (!args.quiet)
    std::fprintf(
        stderr,
        "cdpr: campaign: %zu runs (%zu failed, %zu done before) over %d process%s -> %s/runs.csv\n",
        outcome.runs, outcome.failed, outcome.skipped, outcome.ranks,
        outcome.ranks == 1 ? "" : "es", args.out.c_str());
  if (args.figures) {
    const int rc = run_python_module("cdpr_study.campaign", args.out);
    if (rc != 0) {
      std::fprintf(stderr,
                   "cdpr: %s: summary.md and the figures could not be made (python exit %d); the "
                   "runs are in %s/runs.csv\n",
                   args.out.c_str(), rc, args.out.c_str());
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace cdpr::cli
