// The job runner (cli/job_runner.h) completes a sink only when the backend delivered every
// selected job exactly once: a backend that drops or repeats a job is an internal error (exit 1)
// whose outputs are kept for a resume but never marked complete. The NumPy sink refuses to
// complete short by itself too, its journal listing only what was written.
#include "cli/job_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <stdexcept>

#include "cli/npy_sink.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/dataset_finish.h"
#include "core_cpu/directory.h"
#include "core_cpu/run_identity.h"
#include "tests/core/dataset_test_support.h"
#include "tests/core/error_support.h"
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

// The two-clip plan's staging in a new directory, and a sink writing into it.
struct SinkRig {
  explicit SinkRig(const fs::path& at = test::tempDir()) : dir(at) {}
  const JobPlan plan = twoClipPlan();
  const fs::path dir;
  const Directory staging = Directory::open(dir.string());
  NpyStaging arrays{staging, plan};
  const OutputRows rows{plan.clips, false};
  JobHashTally listed;
  NpyDatasetSink sink{arrays, staging,          plan,  rows, "manifest.jsonl",
                      false,  plan.jobs.size(), listed};
  Clip output(std::size_t job) const {
    return modifyClip(plan.clips[plan.jobs[job].clip], plan.jobs[job].effort, test::defaultModel());
  }
};

TEST(NpyDatasetSink, RefusesToCompleteShortAndListsWhatWasWritten) {
  SinkRig rig;
  auto& [plan, dir, staging, arrays, rows, listed, sink] = rig;
  for (std::size_t job : {0, 2, 4}) sink.write(job, rig.output(job));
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

// A value that is not finite (which no FAP file can hold) fails the job as it is handed over,
// and the jobs written before it are still listed. (A failure on the writer's thread, a full
// disk, comes back the same way: tests/cli/full_disk.sh.)
TEST(NpyDatasetSink, AValueNotFiniteFailsTheRunAndWhatWasWrittenIsListed) {
  SinkRig rig;
  auto& [plan, dir, staging, arrays, rows, listed, sink] = rig;
  const auto output = [&](std::size_t job) { return rig.output(job); };
  sink.write(0, output(0));
  Clip bad = output(1);
  bad.value(0, affectedFaps().front()) = std::numeric_limits<float>::infinity();
  std::string error;
  try {
    sink.write(1, bad);
    for (std::size_t job = 2; job < plan.jobs.size(); ++job) sink.write(job, output(job));
    sink.complete();
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  sink.keepFinished();
  EXPECT_EQ(sink.finished(), 1u);
  const std::string journal = test::readText(dir / "manifest.jsonl");
  EXPECT_EQ(journal.rfind("{\"job\":0,", 0), 0u) << journal;
  EXPECT_EQ(std::count(journal.begin(), journal.end(), '\n'), 1);
  JobHashTally expected;
  expected.add(0, journal.substr(journal.find("xxh3-128:"), 9 + 32));
  EXPECT_TRUE(listed == expected);
}

// An unsharded run's finish with what it vouches for (the pairs its sink listed): the listing is
// checked and, when it is exactly those pairs, the rows are not read again; any other tally makes
// the finish read and hash every job's rows, and a damaged row is then found.
TEST(NpyFinish, TrustsTheRowsOnlyOfAJournalOfExactlyTheVouchedPairs) {
  const JobPlan plan = twoClipPlan();
  const fs::path dir = test::tempDir();
  fs::create_directory(dir / ".dataset-staging");
  const Directory staging = Directory::open((dir / ".dataset-staging").string());
  recordRunIdentity(staging, RunIdentity{{"command", "augment"}, {"jobs", plan.jobs.size()}});
  writeFileAt(staging, kDatasetFile, npyDatasetJson(plan, nlohmann::ordered_json::object()));
  NpyStaging arrays(staging, plan);
  const OutputRows rows(plan.clips, false);
  JobHashTally listed;
  {
    NpyDatasetSink sink(arrays, staging, plan, rows, "manifest.jsonl", false, plan.jobs.size(),
                        listed);
    for (std::size_t job = 0; job < plan.jobs.size(); ++job) {
      sink.write(job, modifyClip(plan.clips[plan.jobs[job].clip], plan.jobs[job].effort,
                                 test::defaultModel()));
    }
    sink.complete();
  }
  // Job 0's rows, changed behind the journal's back (nothing does this in a real run).
  arrays.writeJob(0, std::vector<float>(plan.clips[0].frames * affectedFaps().size(), 0.0f));
  arrays.sync();  // in the file now
  const JobHashTally none;
  const std::string error = test::inputErrorOf([&] { finishDataset(dir.string(), &none); });
  EXPECT_NE(error.find("job 0: its rows of"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "dataset.json"));
  EXPECT_EQ(finishDataset(dir.string(), &listed).jobs, plan.jobs.size());  // rows not read
  EXPECT_TRUE(fs::exists(dir / "dataset.json"));
  EXPECT_FALSE(fs::exists(dir / ".dataset-staging"));
}

}  // namespace
}  // namespace facemote::cli
