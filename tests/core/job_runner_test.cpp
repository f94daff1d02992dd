// The job runner (cli/job_runner.h) completes a sink only when the backend delivered every
// selected job exactly once: a backend that drops or repeats a job is an internal error (exit 1)
// whose outputs are kept for a resume but never marked complete. The NumPy sink refuses to
// complete short by itself too, its journal listing only what was written.
#include "cli/job_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "cli/npy_sink.h"
#include "core_cpu/directory.h"
#include "tests/core/dataset_test_support.h"
#include "tests/core/modifier_test_support.h"
#include "tests/test_data.h"

namespace facemote::cli {
namespace {

namespace fs = std::filesystem;

// The CPU reference, but with a fault: the last job never delivered, or the first delivered twice.
class FaultyBackend final : public Backend {
 public:
  enum class Fault { kNone, kDropLast, kRepeatFirst };
  explicit FaultyBackend(Fault fault) : fault_(fault) {}
  std::string name() const override { return "faulty"; }
  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink) override {
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (fault_ == Fault::kDropLast && j + 1 == jobs.size()) return;
      const Clip out = modifyClip(clips[jobs[j].clip], jobs[j].effort, model);
      sink(j, out);
      if (fault_ == Fault::kRepeatFirst && j == 0) sink(j, out);
    }
  }

 private:
  Fault fault_;
};

// Records what the runner asks of it.
class RecordingSink final : public OutputSink {
 public:
  std::vector<std::size_t>& written;
  bool& completed;
  bool& kept;
  RecordingSink(std::vector<std::size_t>& w, bool& c, bool& k)
      : written(w), completed(c), kept(k) {}
  void write(std::size_t job, const Clip&) override { written.push_back(job); }
  void complete() override { completed = true; }
  void keepFinished() override { kept = true; }
  std::size_t finished() const override { return written.size(); }
  double samples() const override { return 0; }
  std::string keptWhere() const override { return "kept nowhere"; }
};

JobPlan twoClipPlan() {
  JobPlan plan;
  const std::vector<Clip> clips = test::realClipData();
  for (std::uint32_t c = 0; c < 2; ++c) {
    plan.paths.push_back("clip" + std::to_string(c) + ".fap");
    plan.clipNames.push_back("clip" + std::to_string(c));
    plan.clips.push_back(clips[c]);
    for (float space : {-1.0f, 0.0f, 1.0f}) plan.jobs.push_back({c, {space, 0.5f, -0.5f, 0.0f}});
  }
  return plan;
}

struct Outcome {
  std::vector<std::size_t> written;
  bool completed = false;
  bool kept = false;
  std::string error;  // the stop report, "" when the run succeeded
};

Outcome runWith(FaultyBackend::Fault fault, std::optional<std::vector<std::size_t>> select = {}) {
  const JobPlan plan = twoClipPlan();
  FaultyBackend backend(fault);
  Outcome outcome;
  RunHooks hooks;
  hooks.command = "sweep";
  hooks.outputDir = "out";
  hooks.select = std::move(select);
  try {
    runJobs(
        plan, backend, test::defaultModel(),
        [&] {
          return std::make_unique<RecordingSink>(outcome.written, outcome.completed, outcome.kept);
        },
        hooks);
  } catch (const std::runtime_error& e) {
    outcome.error = e.what();
  }
  return outcome;
}

TEST(JobRunner, CompletesOnceEveryJobArrived) {
  const Outcome outcome = runWith(FaultyBackend::Fault::kNone);
  EXPECT_EQ(outcome.error, "");
  EXPECT_TRUE(outcome.completed);
  EXPECT_EQ(outcome.written, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
}

TEST(JobRunner, DroppedJobIsAnInternalErrorNeverCompleted) {
  const Outcome outcome = runWith(FaultyBackend::Fault::kDropLast);
  EXPECT_FALSE(outcome.completed);
  EXPECT_TRUE(outcome.kept);  // the jobs that did arrive stay for a resume
  EXPECT_NE(outcome.error.find("sweep stopped: 5 of 6 jobs finished, kept nowhere: internal "
                               "error: the backend delivered 5 of 6 jobs (job 5 never came)"),
            std::string::npos)
      << outcome.error;
}

TEST(JobRunner, MissingJobIsNamedByItsPlanIndex) {
  const Outcome outcome =
      runWith(FaultyBackend::Fault::kDropLast, std::vector<std::size_t>{1, 3, 4});
  EXPECT_FALSE(outcome.completed);
  EXPECT_EQ(outcome.written, (std::vector<std::size_t>{1, 3}));
  EXPECT_NE(outcome.error.find("delivered 2 of 3 jobs (job 4 never came)"), std::string::npos)
      << outcome.error;
}

TEST(JobRunner, RepeatedJobIsAnInternalError) {
  const Outcome outcome = runWith(FaultyBackend::Fault::kRepeatFirst);
  EXPECT_FALSE(outcome.completed);
  EXPECT_EQ(outcome.written, (std::vector<std::size_t>{0}));  // the repeat never reaches the sink
  EXPECT_NE(outcome.error.find("internal error: the backend delivered job 0 twice"),
            std::string::npos)
      << outcome.error;
}

TEST(NpyDatasetSink, RefusesToCompleteShortAndListsWhatWasWritten) {
  const JobPlan plan = twoClipPlan();
  const fs::path dir = test::tempDir();
  const Directory staging = Directory::open(dir.string());
  NpyStaging arrays(staging, plan);
  NpyDatasetSink sink(arrays, staging, plan, "manifest.jsonl", false, plan.jobs.size());
  for (std::size_t job : {0, 2, 4}) {
    sink.write(job, modifyClip(plan.clips[plan.jobs[job].clip], plan.jobs[job].effort,
                               test::defaultModel()));
  }
  try {
    sink.complete();
    FAIL() << "a sink short of jobs completed";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("internal error: the dataset holds 3 of the 6 jobs"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(sink.finished(), 3u);
  // The journal lists exactly the jobs written, and their rows hold the listed hashes.
  const std::string journal = test::readText(dir / "manifest.jsonl");
  EXPECT_EQ(std::count(journal.begin(), journal.end(), '\n'), 3);
  for (std::size_t job : {0, 2, 4}) {
    const std::string prefix = "{\"job\":" + std::to_string(job) + ",\"output\":\"outputs.npy\"";
    const std::size_t at = journal.find(prefix);
    ASSERT_NE(at, std::string::npos) << job;
    const std::string hash = journal.substr(journal.find("xxh3-128:", at), 9 + 32);
    EXPECT_TRUE(arrays.holds(job, hash)) << job;
  }
  EXPECT_FALSE(arrays.holds(1, "xxh3-128:00000000000000000000000000000000"));
}

}  // namespace
}  // namespace facemote::cli
