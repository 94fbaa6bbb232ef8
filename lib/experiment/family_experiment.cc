#include "lib/experiment/family_experiment.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "lib/core/status_macros.h"
#include "lib/sim/scenario_presets.h"

namespace uavtrack::experiment {
namespace {

// One scenario to run: its group, seed and set, and how to make its spec.
struct Job {
  std::string group;
  uint64_t seed = 0;
  SeedSet set = SeedSet::kReport;
  std::string preset;  // a paper scenario's name; empty for a family's
};

std::vector<Job> Jobs(const FamilyExperimentOptions& options) {
  std::vector<std::string> families = options.families;
  if (families.empty()) families = sim::ScenarioFamilyNames();
  std::vector<Job> jobs;
  for (const std::string& family : families) {
    for (uint64_t seed : options.tuning_seeds) jobs.push_back({family, seed, SeedSet::kTuning, ""});
    for (uint64_t seed : options.report_seeds) jobs.push_back({family, seed, SeedSet::kReport, ""});
  }
  if (options.paper_scenarios && !options.report_seeds.empty()) {
    for (const std::string& name : sim::ScenarioPresetNames()) {
      jobs.push_back({kPaperScenarioGroup, options.report_seeds.front(), SeedSet::kReport, name});
    }
  }
  return jobs;
}

absl::StatusOr<FamilyScenarioResult> RunJob(const Job& job, const FamilyExperimentOptions& options) {
  FamilyScenarioResult result;
  result.group = job.group;
  result.seed = job.seed;
  result.set = job.set;
  sim::ScenarioSpec spec;
  std::vector<HoverInterval> hovers;
  if (job.preset.empty()) {
    sim::FamilyOptions family;
    family.mocap_dir = options.mocap_dir;
    family.num_scans = options.num_scans;
    UAVTRACK_ASSIGN_OR_RETURN(sim::FamilyScenario drawn, sim::DrawFamilyScenario(job.group, job.seed, family));
    for (const sim::FamilyTarget& target : drawn.draw.targets) {
      for (const sim::FamilyHover& hover : target.hovers) {
        hovers.push_back({target.id, hover.start_s, hover.duration_s});
      }
    }
    spec = std::move(drawn.spec);
  } else {
    sim::PresetOptions preset;
    preset.mocap_dir = options.mocap_dir;
    preset.num_scans = options.num_scans;
    UAVTRACK_ASSIGN_OR_RETURN(spec, sim::MakeScenarioPreset(job.preset, preset));
  }
  FamilyRunOptions run;
  run.noise_seed = job.seed;
  run.detectors = options.detectors;
  run.associations = options.associations;
  run.tracker = options.tracker;
  run.hovers = std::move(hovers);
  UAVTRACK_ASSIGN_OR_RETURN(result.run, RunFamilyScenario(std::move(spec), run));
  return result;
}

absl::Status CheckOptions(const FamilyExperimentOptions& options) {
  if (options.detectors.empty()) return absl::InvalidArgumentError("no detector configuration");
  if (options.jobs < 1) return absl::InvalidArgumentError(absl::StrCat("jobs = ", options.jobs, ": must be >= 1"));
  for (uint64_t seed : options.tuning_seeds) {
    if (std::find(options.report_seeds.begin(), options.report_seeds.end(), seed) != options.report_seeds.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("seed ", seed, " is both a tuning and a report seed: the report seeds must be unseen"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<FamilyExperimentResults> RunFamilyExperiment(const FamilyExperimentOptions& options) {
  UAVTRACK_RETURN_IF_ERROR(CheckOptions(options));
  const std::vector<Job> jobs = Jobs(options);
  std::vector<absl::StatusOr<FamilyScenarioResult>> done(jobs.size(), absl::UnknownError("not run"));
  std::atomic<size_t> next{0};
  std::atomic<size_t> finished{0};
  absl::Mutex progress_mutex;  // one progress call at a time; guards no data
  auto worker = [&] {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      done[i] = RunJob(jobs[i], options);
      const size_t count = ++finished;
      if (options.progress) {
        absl::MutexLock lock(&progress_mutex);
        options.progress(count, jobs.size());
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(options.jobs, static_cast<int>(jobs.size())); ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();

  FamilyExperimentResults results;
  results.options = options;
  results.options.progress = nullptr;
  for (auto& result : done) {
    if (!result.ok()) return result.status();
    results.scenarios.push_back(*std::move(result));
  }
  return results;
}

}  // namespace uavtrack::experiment
